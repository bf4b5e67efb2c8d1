#include "controller/parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>

namespace tauguard::controller {

ParameterError::ParameterError(std::string file, std::string field, std::string reason)
    : std::runtime_error(file + ": " + field + ": " + reason),
      file_(std::move(file)),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw ParameterError(file_, field, reason);
  }

  static std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  static std::string at(const YAML::Node& n) {
    if (n.Mark().line < 0) return "";
    return " (line " + std::to_string(n.Mark().line + 1) + ")";
  }

  YAML::Node section(const YAML::Node& root, const std::string& key, bool required) const {
    YAML::Node n = root[key];
    if (!n) {
      if (required) fail(key, "missing required section");
      return n;
    }
    if (!n.IsMap()) fail(key, "expected a mapping" + at(n));
    return n;
  }

  void onlyKeys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> keys) const {
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(join(path, "(key)"), "keys must be plain names" + at(kv.first));
      const std::string k = kv.first.Scalar();
      bool ok = false;
      for (const char* allowed : keys) ok = ok || k == allowed;
      if (!ok) fail(join(path, k), "unknown parameter" + at(kv.first));
    }
  }

  /// Reads a scalar of type T; absent -> false (if required: error). \p expected names the
  /// type in messages ("a number", "an integer", ...).
  template <typename T>
  bool scalar(const YAML::Node& map, const std::string& path, const std::string& key, T& out, bool required,
              const char* expected) const {
    const std::string field = join(path, key);
    YAML::Node n = map ? map[key] : YAML::Node();
    if (!n) {
      if (required) fail(field, "missing required parameter");
      return false;
    }
    if (!n.IsScalar()) fail(field, std::string("expected ") + expected + at(n));
    try {
      out = n.as<T>();
    } catch (const YAML::Exception&) {
      fail(field, std::string("expected ") + expected + ", got '" + n.Scalar() + "'" + at(n));
    }
    return true;
  }

  /// Reads a finite number; absent -> false (if required: error).
  bool number(const YAML::Node& map, const std::string& path, const std::string& key, double& out,
              bool required) const {
    if (!scalar(map, path, key, out, required, "a number")) return false;
    if (!std::isfinite(out)) fail(join(path, key), "must be finite" + at(map[key]));
    return true;
  }
  bool integer(const YAML::Node& map, const std::string& path, const std::string& key, int& out, bool required) const {
    return scalar(map, path, key, out, required, "an integer");
  }
  bool boolean(const YAML::Node& map, const std::string& path, const std::string& key, bool& out, bool required) const {
    return scalar(map, path, key, out, required, "true or false");
  }
  bool text(const YAML::Node& map, const std::string& path, const std::string& key, std::string& out, bool required) const {
    return scalar(map, path, key, out, required, "a string");
  }

  void positive(const std::string& field, double v) const {
    if (!(v > 0.0)) fail(field, "must be > 0, got " + str(v));
  }
  void nonNegative(const std::string& field, double v) const {
    if (!(v >= 0.0)) fail(field, "must be >= 0, got " + str(v));
  }
  static std::string str(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

Config parse(const YAML::Node& root, const std::string& file) {
  Reader r(file);
  Config c;
  if (!root || root.IsNull()) r.fail("(root)", "empty parameter file");
  if (!root.IsMap()) r.fail("(root)", "expected a mapping at the top level");
  r.onlyKeys(root, "", {"collision", "transition", "mode", "classical_epsilon", "gravity_compensation",
                        "joint_limits", "cartesian", "posture"});

  // collision
  {
    const YAML::Node n = r.section(root, "collision", true);
    r.onlyKeys(n, "collision", {"F_max", "d0", "zeta", "max_pairs", "form", "priority", "project"});
    if (const YAML::Node pr = n["project"]) {
      const bool all = pr.IsScalar() && pr.as<std::string>() == "all";
      if (!all) {
        if (!pr.IsSequence()) r.fail("collision.project", "must be 'all' or a list of [link_a, link_b] pairs");
        for (std::size_t i = 0; i < pr.size(); ++i) {
          if (!pr[i].IsSequence() || pr[i].size() != 2 || !pr[i][0].IsScalar() || !pr[i][1].IsScalar())
            r.fail("collision.project[" + std::to_string(i) + "]", "must be a pair [link_a, link_b] of link names");
          c.projected_links.emplace_back(pr[i][0].as<std::string>(), pr[i][1].as<std::string>());
        }
      }
    }
    r.number(n, "collision", "F_max", c.potential.F_max, true);
    r.positive("collision.F_max", c.potential.F_max);
    r.number(n, "collision", "d0", c.potential.d0, true);
    if (!std::isfinite(c.potential.F_max / (c.potential.d0 * c.potential.d0)))
      r.fail("collision.d0", "F_max / d0^2 (the field's stiffness scale) overflows");
    r.positive("collision.d0", c.potential.d0);
    r.number(n, "collision", "zeta", c.zeta, true);
    r.nonNegative("collision.zeta", c.zeta);
    r.integer(n, "collision", "max_pairs", c.max_pairs, true);
    if (c.max_pairs < 1 || c.max_pairs > 1024)
      r.fail("collision.max_pairs", "must be in [1, 1024], got " + std::to_string(c.max_pairs));
    std::string s;
    if (r.text(n, "collision", "form", s, false)) {
      if (s == "two_row") c.form = PairForm::TwoRow;
      else if (s == "relative") c.form = PairForm::Relative;
      else r.fail("collision.form", "must be two_row or relative, got '" + s + "'");
    }
    if (r.text(n, "collision", "priority", s, false)) {
      if (s == "identity") c.priority = PriorityOrder::Identity;
      else if (s == "distance") c.priority = PriorityOrder::Distance;
      else if (s == "input") c.priority = PriorityOrder::Input;
      else if (s == "project") c.priority = PriorityOrder::Project;
      else r.fail("collision.priority", "must be identity, distance, input or project, got '" + s + "'");
      if (c.priority == PriorityOrder::Project && c.projected_links.empty())
        r.fail("collision.priority", "'project' orders by the collision.project list, which is missing or empty");
    }
  }

  // transition
  {
    const YAML::Node n = r.section(root, "transition", true);
    r.onlyKeys(n, "transition", {"shape", "z1", "z2", "N_prime_max", "torque_rate", "sigma_lo", "sigma_hi"});
    std::string s;
    if (r.text(n, "transition", "shape", s, false)) {
      if (s == "cubic") c.shaping.shape = TransitionShape::Cubic;
      else if (s == "affine") c.shaping.shape = TransitionShape::Affine;
      else r.fail("transition.shape", "must be cubic or affine, got '" + s + "'");
    }
    r.number(n, "transition", "z1", c.shaping.z1, true);
    r.nonNegative("transition.z1", c.shaping.z1);
    double z2 = 0.0, Np = 0.0;
    const bool has_z2 = r.number(n, "transition", "z2", z2, false);
    const bool has_Np = r.number(n, "transition", "N_prime_max", Np, false);
    if (has_z2 && !(z2 > c.shaping.z1))
      r.fail("transition.z2", "must be > transition.z1 (" + Reader::str(c.shaping.z1) + "), got " + Reader::str(z2));
    if (has_Np) r.positive("transition.N_prime_max", Np);
    double Np_rate = 0.0;
    bool has_rate = false;
    if (const YAML::Node t = n["torque_rate"]) {
      if (!t.IsMap()) r.fail("transition.torque_rate", "expected a mapping");
      r.onlyKeys(t, "transition.torque_rate", {"tau_dot_max", "z_dot_max", "tau_sec_max"});
      double td = 0.0, zd = 0.0, ts = 0.0;
      r.number(t, "transition.torque_rate", "tau_dot_max", td, true);
      r.positive("transition.torque_rate.tau_dot_max", td);
      r.number(t, "transition.torque_rate", "z_dot_max", zd, true);
      r.positive("transition.torque_rate.z_dot_max", zd);
      r.number(t, "transition.torque_rate", "tau_sec_max", ts, true);
      r.positive("transition.torque_rate.tau_sec_max", ts);
      Np_rate = maxSlopeFromTorqueRate(td, zd, ts);  // Eq. (39)
      has_rate = true;
    }
    if (!has_z2 && !has_Np && !has_rate)
      r.fail("transition.z2", "missing: give z2, N_prime_max or torque_rate");
    // The first of z2, N_prime_max, torque_rate given defines z2; the others must agree.
    double N_ref = 0.0;
    std::string ref_field;
    if (has_z2) {
      c.shaping.z2 = z2;
      N_ref = maxSlope(c.shaping);
      ref_field = "transition.z2";
    } else if (has_Np) {
      c.shaping = shapingFromMaxSlope(c.shaping.shape, c.shaping.z1, Np);
      N_ref = Np;
      ref_field = "transition.N_prime_max";
    } else {
      c.shaping = shapingFromMaxSlope(c.shaping.shape, c.shaping.z1, Np_rate);
      N_ref = Np_rate;
      ref_field = "transition.torque_rate";
    }
    auto agree = [&](bool has, double N, const std::string& field) {
      if (has && std::abs(N - N_ref) > 0.01 * N_ref)
        r.fail(field, "N'_max " + Reader::str(N) + " 1/m contradicts " + ref_field + " (N'_max " +
                          Reader::str(N_ref) + " 1/m)");
    };
    if (!(std::isfinite(c.shaping.z2) && c.shaping.z2 > c.shaping.z1 && std::isfinite(maxSlope(c.shaping))))
      r.fail(ref_field, "gives a transition interval [z1, z2] = [" + Reader::str(c.shaping.z1) + ", " + Reader::str(c.shaping.z2) +
                            "] that is empty or infinite");
    agree(has_Np && ref_field != "transition.N_prime_max", Np, "transition.N_prime_max");
    agree(has_rate && ref_field != "transition.torque_rate", Np_rate, "transition.torque_rate");
    r.number(n, "transition", "sigma_lo", c.rank.sigma_lo, false);
    r.nonNegative("transition.sigma_lo", c.rank.sigma_lo);
    r.number(n, "transition", "sigma_hi", c.rank.sigma_hi, false);
    if (!(c.rank.sigma_hi > c.rank.sigma_lo))
      r.fail("transition.sigma_hi", "must be > transition.sigma_lo (" + Reader::str(c.rank.sigma_lo) + "), got " +
                                        Reader::str(c.rank.sigma_hi));
  }

  // mode
  {
    std::string s;
    if (r.text(root, "", "mode", s, false)) {
      if (s == "shaped") c.mode = ProjectionMode::Shaped;
      else if (s == "classical") c.mode = ProjectionMode::Classical;
      else r.fail("mode", "must be shaped or classical, got '" + s + "'");
    }
    if (r.number(root, "", "classical_epsilon", c.classical_epsilon, false))
      r.positive("classical_epsilon", c.classical_epsilon);
    r.boolean(root, "", "gravity_compensation", c.gravity_compensation, false);
  }

  // joint_limits
  if (const YAML::Node n = r.section(root, "joint_limits", false)) {
    auto& j = c.joint_limits;
    r.onlyKeys(n, "joint_limits", {"enabled", "tau_max", "d0", "zeta", "z1", "z2"});
    r.boolean(n, "joint_limits", "enabled", j.enabled, false);
    if (r.number(n, "joint_limits", "tau_max", j.field.F_max, false)) r.positive("joint_limits.tau_max", j.field.F_max);
    if (r.number(n, "joint_limits", "d0", j.field.d0, false)) r.positive("joint_limits.d0", j.field.d0);
    if (r.number(n, "joint_limits", "zeta", j.zeta, false)) r.nonNegative("joint_limits.zeta", j.zeta);
    if (r.number(n, "joint_limits", "z1", j.shaping.z1, false)) r.nonNegative("joint_limits.z1", j.shaping.z1);
    r.number(n, "joint_limits", "z2", j.shaping.z2, false);
    if (!(j.shaping.z2 > j.shaping.z1))
      r.fail("joint_limits.z2", "must be > joint_limits.z1 (" + Reader::str(j.shaping.z1) + "), got " +
                                    Reader::str(j.shaping.z2));
    j.shaping.shape = c.shaping.shape;
  }

  // cartesian
  {
    const YAML::Node n = r.section(root, "cartesian", true);
    auto& k = c.cartesian;
    r.onlyKeys(n, "cartesian", {"enabled", "link", "K_t", "K_r", "zeta", "lambda_reg"});
    r.boolean(n, "cartesian", "enabled", k.enabled, true);
    r.text(n, "cartesian", "link", k.link, k.enabled);
    if (k.enabled && k.link.empty()) r.fail("cartesian.link", "must name a link");
    r.number(n, "cartesian", "K_t", k.K_t, k.enabled);
    r.nonNegative("cartesian.K_t", k.K_t);
    r.number(n, "cartesian", "K_r", k.K_r, k.enabled);
    r.nonNegative("cartesian.K_r", k.K_r);
    if (r.number(n, "cartesian", "zeta", k.zeta, false)) r.nonNegative("cartesian.zeta", k.zeta);
    if (r.number(n, "cartesian", "lambda_reg", k.lambda_reg, false)) r.nonNegative("cartesian.lambda_reg", k.lambda_reg);
  }

  // posture
  if (const YAML::Node n = r.section(root, "posture", false)) {
    auto& p = c.posture;
    r.onlyKeys(n, "posture", {"enabled", "stiffness", "zeta"});
    r.boolean(n, "posture", "enabled", p.enabled, false);
    if (r.number(n, "posture", "stiffness", p.stiffness, false)) r.nonNegative("posture.stiffness", p.stiffness);
    if (r.number(n, "posture", "zeta", p.zeta, false)) r.nonNegative("posture.zeta", p.zeta);
  }
  return c;
}

}  // namespace

Config loadConfigString(const std::string& yaml, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw ParameterError(source_name, "(syntax)", "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  try {
    return parse(root, source_name);
  } catch (const YAML::Exception& e) {
    // Safety net: a shape the reader did not expect is still reported as a parameter error.
    throw ParameterError(source_name, "line " + std::to_string(e.mark.line + 1), "unexpected YAML: " + e.msg);
  }
}

Config loadConfigFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParameterError(path, "(file)", "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return loadConfigString(ss.str(), path);
}

}  // namespace tauguard::controller
