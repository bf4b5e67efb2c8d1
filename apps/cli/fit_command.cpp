#include "apps/cli/fit_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>

#include "collision_server/distance_query.hpp"
#include "controller/controller_core.hpp"
#include "controller/parameters.hpp"
#include "services/common/cli_args.hpp"
#include "services/config/config_reader.hpp"
#include "services/model/urdf_loader.hpp"

namespace tauguard::cli {
namespace fs = std::filesystem;
namespace {

/// The control period `--controller` sizes the report margin for [s] (the bridges' default).
constexpr double kControlPeriod = 0.001;

constexpr const char* kUsage =
    "usage: tauguard fit URDF -o DIR [options]\n"
    "\n"
    "Fits swept-sphere volumes (spheres, capsules, lozenges) around every vertex of each link's\n"
    "collision meshes (visual meshes for a link without <collision>), then samples random\n"
    "configurations for the pair matrix. Writes into DIR:\n"
    "  <robot>.collision.yaml   the collision model (docs/collision.md), read by the collision "
    "server\n"
    "  <robot>.srdf             <disable_collisions> with the reason (Adjacent, Always, Never)\n"
    "  <robot>.fit.txt          the fit report (per link: volumes, excess over the convex hull, "
    "margin)\n"
    "The YAML is loaded back with the collision server's loader and every vertex is checked "
    "inside\n"
    "its link's volumes; exit 1 if one is not.\n"
    "\n"
    "  -o, --output DIR       output folder (created)\n"
    "  --package-path DIR     folder holding ROS packages for package:// URIs (repeatable; then\n"
    "                         ROS_PACKAGE_PATH)\n"
    "  --max-volumes N        most volumes per link (default 2; a lozenge counts as one)\n"
    "  --split-gain G         a link gets one more volume when that removes this fraction of the\n"
    "                         volume of the union of its volumes (default 0.15)\n"
    "  --inflate M            margin added to every radius [m] (default 0)\n"
    "  --skip L1,L2           links given no volume\n"
    "  --single L1,L2         links given one volume whatever --max-volumes (each lozenge a\n"
    "                         link is split into is two more volumes in every pair it checks)\n"
    "  --shapes LIST          shapes allowed: sphere,capsule,lozenge (default all)\n"
    "  --samples N            pair matrix: random configurations (default 20000)\n"
    "  --never-margin M       pair matrix: disable pairs never closer than M [m] (default: the\n"
    "                         reporting distance max(d0, z2) + margin = 0.19)\n"
    "  --always-fraction F    pair matrix: disable pairs in contact in >= F of samples (0.95)\n"
    "  --contact-margin M     pair matrix: in contact = closer than M [m] (default 0.01; 0: only\n"
    "                         penetration counts, as MoveIt's \"Always\")\n"
    "  --home q1,q2,...       the default posture (default: q = 0 clamped into the limits)\n"
    "  --controller FILE      the controller parameters the model serves: its reporting distance\n"
    "                         is max(d0, z2) of FILE plus the closest approach within the\n"
    "                         controller's default maximum contact age at 1 kHz at the URDF's\n"
    "                         velocity limits (what the controller checks at start-up), to the\n"
    "                         mm; default d0 0.10, z2 0.13, margin 0.06 m (Table III: 0.19 m).\n"
    "                         --never-margin's default follows it\n"
    "  --seed S               sampling seed (default 1)\n"
    "  --help                 this text\n";

std::vector<std::string> splitComma(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(',', start);
    const std::string item =
        s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!item.empty()) out.push_back(item);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

Eigen::VectorXd clampedZero(const model::Model& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nv);
  for (int k = 0; k < model.nv; ++k) {
    const model::JointInfo& j = model.joints[static_cast<std::size_t>(k)];
    q[k] = std::clamp(0.0, std::isfinite(j.lower) ? j.lower : -1e9,
                      std::isfinite(j.upper) ? j.upper : 1e9);
  }
  return q;
}

double loadedWorstMargin(const model::Model& model, const collision::CollisionModel& cm,
                         const fit::RobotFit& fit, std::string* worst_link) {
  double worst = std::numeric_limits<double>::infinity();
  collision::Volume point;
  point.type = collision::VolumeType::Sphere;
  point.radius = 0.0;
  point.finalize();
  for (const fit::FittedLink& l : fit.links) {
    const int link = model.linkIndex(l.link);
    std::vector<int> mine;
    for (std::size_t v = 0; v < cm.volumes.size(); ++v)
      if (cm.volumes[v].link == link) mine.push_back(static_cast<int>(v));
    std::vector<collision::PlacedVolume> placed(mine.size());
    for (std::size_t k = 0; k < mine.size(); ++k)
      collision::placeVolume(cm.volumes[static_cast<std::size_t>(mine[k])], model::SE3::Identity(),
                             placed[k]);
    for (const fit::Vec3& p : l.points) {
      model::SE3 at;
      at.p = p;
      collision::PlacedVolume pp;
      collision::placeVolume(point, at, pp);
      double inside = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < mine.size(); ++k) {
        const auto& vol = cm.volumes[static_cast<std::size_t>(mine[k])];
        inside = std::max(inside, -collision::volumeDistance(point, pp, vol, placed[k]).distance);
      }
      if (inside < worst) {
        worst = inside;
        if (worst_link) *worst_link = l.link;
      }
    }
  }
  return worst;
}

fit::PairMatrix pairMatrixOf(const model::Model& model, const collision::CollisionModel& cm,
                             const Eigen::VectorXd& q_default, const fit::PairMatrixOptions& o) {
  collision::CollisionModel all = cm;
  all.disabled_links.clear();
  collision::finalizeCollisionModel(model, all);
  std::vector<int> links;
  for (const collision::Volume& v : all.volumes) links.push_back(v.link);
  collision::CollisionData data(model, all);
  std::map<std::pair<int, int>, std::vector<int>> by_link;  // link pair -> checked volume pairs
  for (std::size_t i = 0; i < all.pairs.size(); ++i) {
    int a = all.volumes[static_cast<std::size_t>(all.pairs[i].a)].link;
    int b = all.volumes[static_cast<std::size_t>(all.pairs[i].b)].link;
    by_link[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(i));
  }
  auto distances = [&](const Eigen::VectorXd& q, const std::vector<fit::LinkPair>& pairs,
                       const std::vector<char>& wanted, std::vector<double>& d) {
    collision::computeDistances(model, all, data, q);  // places every volume at q
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (!wanted[i]) continue;
      double best = std::numeric_limits<double>::infinity();
      auto it = by_link.find({pairs[i].link_a, pairs[i].link_b});
      if (it != by_link.end())
        for (int p : it->second)
          best = std::min(
              best,
              collision::pairDistance(all, data, all.pairs[static_cast<std::size_t>(p)]).distance);
      d[i] = best;
    }
  };
  return fit::computePairMatrix(model, links, distances, q_default, o);
}

int fitMain(int argc, char** argv) {
  std::string urdf, out_dir;
  fit::RobotFitOptions fo;
  fit::PairMatrixOptions po;
  bool never_given = false;
  std::vector<double> home;
  std::string controller_file;
  try {
    ArgReader args(argc, argv);
    while (args.next()) {
      if (args.isHelp()) {
        std::cout << kUsage;
        return 0;
      } else if (args.is("-o") || args.is("--output"))
        out_dir = args.value();
      else if (args.is("--package-path"))
        fo.package_path.push_back(args.value());
      else if (args.is("--max-volumes")) {
        fo.fit.max_volumes = static_cast<int>(args.whole());
        if (fo.fit.max_volumes < 1 || fo.fit.max_volumes > 8)
          throw UsageError("--max-volumes must be 1..8");
      } else if (args.is("--split-gain"))
        fo.fit.split_gain = args.number(0.0);
      else if (args.is("--inflate"))
        fo.fit.inflation = args.number(0.0);
      else if (args.is("--skip"))
        fo.skip_links = splitComma(args.value());
      else if (args.is("--single"))
        fo.single_links = splitComma(args.value());
      else if (args.is("--shapes")) {
        fo.fit.allow_sphere = fo.fit.allow_capsule = fo.fit.allow_lozenge = false;
        for (const std::string& s : splitComma(args.value())) {
          if (s == "sphere")
            fo.fit.allow_sphere = true;
          else if (s == "capsule")
            fo.fit.allow_capsule = true;
          else if (s == "lozenge")
            fo.fit.allow_lozenge = true;
          else
            throw UsageError("--shapes: unknown shape '" + s + "' (sphere, capsule, lozenge)");
        }
      } else if (args.is("--samples")) {
        po.samples = static_cast<int>(args.whole());
        if (po.samples < 1) throw UsageError("--samples must be >= 1");
      } else if (args.is("--never-margin"))
        po.margin = args.number(0.0), never_given = true;
      else if (args.is("--always-fraction")) {
        po.always_fraction = args.number(0.0);
        if (!(po.always_fraction > 0 && po.always_fraction <= 1))
          throw UsageError("--always-fraction must be in (0, 1]");
      } else if (args.is("--contact-margin")) {
        po.contact_margin = args.number(0.0);
        if (!(po.contact_margin >= 0)) throw UsageError("--contact-margin must be >= 0");
      } else if (args.is("--home"))
        home = parseNumberList(args.value(), "--home");
      else if (args.is("--controller"))
        controller_file = args.value();
      else if (args.is("--seed"))
        po.seed = static_cast<unsigned>(args.whole());
      else if (!args.arg().empty() && args.arg()[0] != '-' && urdf.empty())
        urdf = args.arg();
      else
        args.unknown();
    }
    if (urdf.empty()) throw UsageError("no URDF given");
    if (out_dir.empty()) throw UsageError("no output folder (-o DIR)");
  } catch (const UsageError& e) {
    std::cerr << "tauguard fit: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    const model::Model model = model::loadUrdfFile(urdf);
    Eigen::VectorXd q_home = clampedZero(model);
    if (!home.empty()) {
      if (static_cast<int>(home.size()) != model.nv)
        throw UsageError("--home has " + std::to_string(home.size()) + " values, the robot " +
                         std::to_string(model.nv) + " joints");
      for (int k = 0; k < model.nv; ++k) q_home[k] = home[static_cast<std::size_t>(k)];
    }
    const fit::RobotFit rf = fit::fitRobot(urdf, fo);
    fs::create_directories(out_dir);
    const std::string stem = fs::path(urdf).stem().string();
    const fs::path yaml = fs::path(out_dir) / (stem + ".collision.yaml");
    const fs::path srdf = fs::path(out_dir) / (stem + ".srdf");
    const fs::path report = fs::path(out_dir) / (stem + ".fit.txt");
    const std::string urdf_rel =
        // Lexically, without resolving symbolic links: ../shared stays ../shared in every clone.
        fs::absolute(urdf)
            .lexically_normal()
            .lexically_relative(fs::absolute(out_dir).lexically_normal())
            .string();
    fit::ReportingOptions ro;
    // 1. the volumes, loaded back as the collision server loads them, vertices checked inside.
    writeFile(yaml, fit::collisionYaml(rf, urdf_rel, "", ro));
    collision::CollisionModel cm = collision::loadCollisionYaml(model, yaml.string());
    // The field the model is to report for, and the margin for the approach its volumes allow
    // within the controller's default maximum age (its start-up check,
    // controller::checkReportReach), to the mm.
    std::optional<controller::Config> served;
    if (!controller_file.empty()) served = controller::loadConfigFile(controller_file);
    auto sizeMargin = [&](const collision::CollisionModel& of) {
      const controller::ReportReach reach = controller::reportReachOf(
          model, of, *served, controller::kDefaultMaxContactAge, kControlPeriod);
      return std::ceil((reach.needed() - std::max(ro.d0, ro.z2)) * 1e3 - 1e-9) * 1e-3;
    };
    if (served) {
      // First on every non-adjacent pair: the pair matrix's "never" margin follows from it.
      ro.d0 = served->potential.d0;
      ro.z2 = served->shaping.z2;
      ro.margin = sizeMargin(cm);
      writeFile(yaml, fit::collisionYaml(rf, urdf_rel, "", ro));
      cm = collision::loadCollisionYaml(model, yaml.string());
    }
    if (!never_given) po.margin = ro.margin + std::max(ro.d0, ro.z2);
    std::string worst_link;
    const double margin = loadedWorstMargin(model, cm, rf, &worst_link);
    // 2. the pair matrix, then the YAML naming the SRDF.
    const fit::PairMatrix pm = pairMatrixOf(model, cm, q_home, po);
    writeFile(srdf, fit::srdfText(model, pm, po));
    writeFile(yaml, fit::collisionYaml(rf, urdf_rel, srdf.filename().string(), ro));
    cm = collision::loadCollisionYaml(model, yaml.string());
    if (served) {
      // Then on the pairs the SRDF leaves: the smallest margin the controller accepts (a pair
      // disabled as never closer than the first margin is never within a smaller one either).
      const double margin_kept = sizeMargin(cm);
      if (margin_kept < ro.margin) {
        ro.margin = margin_kept;
        writeFile(yaml, fit::collisionYaml(rf, urdf_rel, srdf.filename().string(), ro));
        cm = collision::loadCollisionYaml(model, yaml.string());
      }
    }
    std::string text = fit::fitReport(rf);
    char buf[512];
    std::snprintf(
        buf, sizeof buf,
        "enclosure check on the written YAML (collision engine): worst vertex margin %.4f mm%s\n",
        1e3 * margin, margin >= 0 ? "" : " -- A VERTEX IS OUTSIDE");
    text += buf;
    std::snprintf(
        buf, sizeof buf,
        "pair matrix: %d link pairs over %d samples: %d adjacent, %d always in contact (closer "
        "than %.3f m), %d never closer than %.3f m disabled; %d kept\n",
        static_cast<int>(pm.pairs.size()), pm.samples, pm.adjacent, pm.always, po.contact_margin,
        pm.never, po.margin, pm.kept);
    text += buf;
    const double reach = std::max(ro.d0, ro.z2);
    for (const fit::PairStats& s : pm.pairs) {
      const char* a = model.links[static_cast<std::size_t>(s.pair.link_a)].name.c_str();
      const char* b = model.links[static_cast<std::size_t>(s.pair.link_b)].name.c_str();
      if (s.reason == fit::PairReason::Always && s.colliding > 0)
        // Given up on purpose: say how often these volumes do penetrate.
        std::snprintf(buf, sizeof buf,
                      "disabled %s - %s: in contact in %.1f %% of the samples, penetrating in "
                      "%.1f %%, never more than %.4f m apart\n",
                      a, b, 100.0 * s.in_contact / pm.samples, 100.0 * s.colliding / pm.samples,
                      s.max_distance);
      else if (s.reason == fit::PairReason::Kept && s.max_distance < reach)
        // A field reaching farther than max_distance acts on this pair in every posture.
        std::snprintf(buf, sizeof buf,
                      "kept %s - %s: always within %.4f m (from %.4f m): a controller's d0 above "
                      "that acts on it in every posture\n",
                      a, b, s.max_distance, s.min_distance);
      else
        continue;
      text += buf;
    }
    std::snprintf(buf, sizeof buf,
                  "collision model: %zu volumes, %zu checked pairs, reporting distance %.3f m = "
                  "max(d0 %.3f, z2 %.3f) + margin %.3f (%s)\n",
                  cm.volumes.size(), cm.pairs.size(), std::max(ro.d0, ro.z2) + ro.margin, ro.d0,
                  ro.z2, ro.margin,
                  controller_file.empty() ? "Table III" : controller_file.c_str());
    text += buf;
    for (const fit::LinkPair& p : pm.colliding_at_default) {
      double d = 0;
      for (const fit::PairStats& s : pm.pairs)
        if (s.pair.link_a == p.link_a && s.pair.link_b == p.link_b) d = s.default_distance;
      std::snprintf(buf, sizeof buf,
                    "warning: %s and %s are in collision at the default posture (d = %.4f m)\n",
                    model.links[static_cast<std::size_t>(p.link_a)].name.c_str(),
                    model.links[static_cast<std::size_t>(p.link_b)].name.c_str(), d);
      text += buf;
    }
    writeFile(report, text);
    std::cout << text << "wrote " << yaml.string() << ", " << srdf.string() << ", "
              << report.string() << "\n";
    if (!(margin >= 0)) {
      std::cerr << "tauguard fit: a vertex of " << worst_link << " is outside its volumes\n";
      return 1;
    }
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "tauguard fit: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tauguard fit: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::cli
