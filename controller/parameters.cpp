#include "controller/parameters.hpp"

#include "services/config/config_reader.hpp"

#include <cmath>
#include <optional>
#include <sstream>

namespace tauguard::controller {

namespace {

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Config parse(const ConfigFile& file) {
  ConfigMap root = file.root().map();
  Config c;

  // collision
  {
    ConfigMap n = root.requireSection("collision");
    if (const std::optional<ConfigValue> pr = n.find("project")) {
      const bool all = pr->isScalar() && pr->text() == "all";
      if (!all) {
        if (!pr->isList()) pr->fail("must be 'all' or a list of [link_a, link_b] pairs");
        const ConfigList pairs = pr->list();
        for (std::size_t i = 0; i < pairs.size(); ++i) {
          const ConfigValue p = pairs[i];
          if (!p.isList() || p.list().size() != 2)
            p.fail("must be a pair [link_a, link_b] of link names");
          c.projected_links.emplace_back(p.list()[0].text(), p.list()[1].text());
        }
      }
    }
    c.potential.F_max = n.requireNumber("F_max", positive);
    const ConfigValue d0 = n.require("d0");
    c.potential.d0 = d0.number(positive);
    if (!std::isfinite(c.potential.F_max / (c.potential.d0 * c.potential.d0)))
      d0.fail("F_max / d0^2 (the field's stiffness scale) overflows");
    c.zeta = n.requireNumber("zeta", nonNegative);
    c.max_pairs = n.requireInteger("max_pairs", 1, 1024);
    const std::string form = n.choice("form", "two_row", {"two_row", "relative"});
    c.form = form == "relative" ? PairForm::Relative : PairForm::TwoRow;
    if (const std::optional<ConfigValue> pv = n.find("priority")) {
      const std::string s = pv->choice({"identity", "distance", "input", "project"});
      if (s == "identity")
        c.priority = PriorityOrder::Identity;
      else if (s == "distance")
        c.priority = PriorityOrder::Distance;
      else if (s == "input")
        c.priority = PriorityOrder::Input;
      else
        c.priority = PriorityOrder::Project;
      if (c.priority == PriorityOrder::Project && c.projected_links.empty())
        pv->fail("'project' orders by the collision.project list, which is missing or empty");
    }
    n.finish();
  }

  // transition
  {
    ConfigMap n = root.requireSection("transition");
    const std::string shape = n.choice("shape", "cubic", {"cubic", "affine"});
    c.shaping.shape = shape == "affine" ? TransitionShape::Affine : TransitionShape::Cubic;
    c.shaping.z1 = n.requireNumber("z1", nonNegative);
    const std::optional<ConfigValue> z2v = n.find("z2");
    const double z2 = z2v ? z2v->number() : 0.0;
    if (z2v && !(z2 > c.shaping.z1))
      z2v->fail("must be > transition.z1 (" + str(c.shaping.z1) + "), got " + str(z2));
    const std::optional<double> Np = n.optionalNumber("N_prime_max", positive);
    std::optional<double> Np_rate;
    std::optional<ConfigValue> rate_value = n.find("torque_rate");
    if (rate_value) {
      ConfigMap t = rate_value->map();
      const double td = t.requireNumber("tau_dot_max", positive);
      const double zd = t.requireNumber("z_dot_max", positive);
      const double ts = t.requireNumber("tau_sec_max", positive);
      t.finish();
      Np_rate = maxSlopeFromTorqueRate(td, zd, ts);  // Eq. (39)
    }
    if (!z2v && !Np && !Np_rate)
      n.failMissing("z2", "missing: give z2, N_prime_max or torque_rate");
    // The first of z2, N_prime_max, torque_rate given defines z2; the others must agree.
    double N_ref = 0.0;
    ConfigValue ref = z2v ? *z2v : Np ? *n.find("N_prime_max") : *rate_value;
    if (z2v) {
      c.shaping.z2 = z2;
      N_ref = maxSlope(c.shaping);
    } else if (Np) {
      c.shaping = shapingFromMaxSlope(c.shaping.shape, c.shaping.z1, *Np);
      N_ref = *Np;
    } else {
      c.shaping = shapingFromMaxSlope(c.shaping.shape, c.shaping.z1, *Np_rate);
      N_ref = *Np_rate;
    }
    if (!(std::isfinite(c.shaping.z2) && c.shaping.z2 > c.shaping.z1 &&
          std::isfinite(maxSlope(c.shaping))))
      ref.fail("gives a transition interval [z1, z2] = [" + str(c.shaping.z1) + ", " +
               str(c.shaping.z2) + "] that is empty or infinite");
    auto agree = [&](const std::optional<double>& N, const char* key) {
      if (!N || n.field(key) == ref.field()) return;
      if (std::abs(*N - N_ref) > 0.01 * N_ref)
        n.find(key)->fail("N'_max " + str(*N) + " 1/m contradicts " + ref.field() + " (N'_max " +
                          str(N_ref) + " 1/m)");
    };
    agree(Np, "N_prime_max");
    agree(Np_rate, "torque_rate");
    c.rank.sigma_lo = n.number("sigma_lo", c.rank.sigma_lo, nonNegative);
    const std::optional<ConfigValue> hi = n.find("sigma_hi");
    if (hi) c.rank.sigma_hi = hi->number();
    if (!(c.rank.sigma_hi > c.rank.sigma_lo)) {
      const std::string why = "must be > transition.sigma_lo (" + str(c.rank.sigma_lo) + "), got " +
                              str(c.rank.sigma_hi);
      if (hi) hi->fail(why);
      throw ConfigError(file.file(), n.line(), "transition.sigma_hi", why + " (the default)");
    }
    n.finish();
  }

  // environment (issue 14): the robot-obstacle class, its own field, damping and shaping.
  // Absent: the class takes the collision and transition values above (F_max, d0, zeta, z1,
  // z2) and fade_time 0.2 s. Present: F_max, d0, zeta, z1, z2 are required.
  c.environment.potential = c.potential;
  c.environment.zeta = c.zeta;
  c.environment.shaping = c.shaping;
  if (root.has("environment")) {
    ConfigMap n = root.section("environment");
    EnvironmentParams& e = c.environment;
    e.potential.F_max = n.requireNumber("F_max", positive);
    const ConfigValue d0 = n.require("d0");
    e.potential.d0 = d0.number(positive);
    if (!std::isfinite(e.potential.F_max / (e.potential.d0 * e.potential.d0)))
      d0.fail("F_max / d0^2 (the field's stiffness scale) overflows");
    e.zeta = n.requireNumber("zeta", nonNegative);
    const std::string shape = n.choice("shape", "cubic", {"cubic", "affine"});
    e.shaping.shape = shape == "affine" ? TransitionShape::Affine : TransitionShape::Cubic;
    e.shaping.z1 = n.requireNumber("z1", nonNegative);
    const ConfigValue z2 = n.require("z2");
    e.shaping.z2 = z2.number();
    if (!(e.shaping.z2 > e.shaping.z1) || !std::isfinite(e.shaping.z2))
      z2.fail("must be finite and > environment.z1 (" + str(e.shaping.z1) + "), got " +
              str(e.shaping.z2));
    e.project = n.boolean("project", e.project);
    e.max_pairs = n.integer("max_pairs", e.max_pairs, 1, 1024);
    e.fade_time = n.number("fade_time", e.fade_time, positive);
    e.max_obstacle_speed = n.number("max_obstacle_speed", e.max_obstacle_speed, nonNegative);
    n.finish();
  }

  // mode
  c.mode = root.choice("mode", "shaped", {"shaped", "classical"}) == "classical"
               ? ProjectionMode::Classical
               : ProjectionMode::Shaped;
  c.classical_epsilon = root.number("classical_epsilon", c.classical_epsilon, positive);
  c.gravity_compensation = root.boolean("gravity_compensation", c.gravity_compensation);
  c.safe_joint_damping = root.number("safe_joint_damping", c.safe_joint_damping, nonNegative);

  // joint_limits
  {
    ConfigMap n = root.section("joint_limits");
    auto& j = c.joint_limits;
    j.enabled = n.boolean("enabled", j.enabled);
    j.field.F_max = n.number("tau_max", j.field.F_max, positive);
    j.field.d0 = n.number("d0", j.field.d0, positive);
    j.zeta = n.number("zeta", j.zeta, nonNegative);
    j.shaping.z1 = n.number("z1", j.shaping.z1, nonNegative);
    const std::optional<ConfigValue> z2 = n.find("z2");
    if (z2) j.shaping.z2 = z2->number();
    if (!(j.shaping.z2 > j.shaping.z1)) {
      const std::string why =
          "must be > joint_limits.z1 (" + str(j.shaping.z1) + "), got " + str(j.shaping.z2);
      if (z2) z2->fail(why);
      throw ConfigError(file.file(), n.line(), "joint_limits.z2", why + " (the default)");
    }
    j.shaping.shape = c.shaping.shape;
    n.finish();
  }

  // cartesian
  {
    ConfigMap n = root.requireSection("cartesian");
    auto& k = c.cartesian;
    k.enabled = n.requireBoolean("enabled");
    if (k.enabled) {
      const ConfigValue link = n.require("link");
      k.link = link.text();
      if (k.link.empty()) link.fail("must name a link");
    } else {
      k.link = n.text("link", k.link);
    }
    k.K_t = k.enabled ? n.requireNumber("K_t", nonNegative) : n.number("K_t", k.K_t, nonNegative);
    k.K_r = k.enabled ? n.requireNumber("K_r", nonNegative) : n.number("K_r", k.K_r, nonNegative);
    k.zeta = n.number("zeta", k.zeta, nonNegative);
    k.lambda_reg = n.number("lambda_reg", k.lambda_reg, nonNegative);
    n.finish();
  }

  // posture
  {
    ConfigMap n = root.section("posture");
    auto& p = c.posture;
    p.enabled = n.boolean("enabled", p.enabled);
    p.stiffness = n.number("stiffness", p.stiffness, nonNegative);
    p.zeta = n.number("zeta", p.zeta, nonNegative);
    n.finish();
  }
  root.finish();
  return c;
}

}  // namespace

Config loadConfigString(const std::string& yaml, const std::string& source_name) {
  return parse(ConfigFile::parse(yaml, source_name));
}

Config loadConfigFile(const std::string& path) {
  return parse(ConfigFile::load(path));
}

}  // namespace tauguard::controller
