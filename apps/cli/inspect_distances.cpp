#include "apps/cli/inspect_distances.hpp"

#include "services/common/cli_args.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "collision_server/distance_query.hpp"
#include "services/common/cli_args.hpp"

namespace tauguard::collision {
namespace {

constexpr const char* kUsage =
    "usage: tauguard inspect distances --robot <path> [--q a,b,c | --q -] [--json] [--max-pairs "
    "N]\n"
    "\n"
    "Reports the collision model (volumes, checked pairs) and, for each configuration, the\n"
    "contact-point pairs within the reporting distance max(d0, z2) + margin, most critical first.\n"
    "\n"
    "  --robot <path>   a collision YAML (its `robot:` names the URDF), a URDF (volumes from its\n"
    "                   <collision> elements), a directory holding one *.collision.yaml (or one\n"
    "                   *.urdf), or a robot name from config/robots/ (e.g. justin19)\n"
    "  --q a,b,c        joint positions [rad, m] in model order (default: all zero);\n"
    "                   `--q -` reads one configuration per line from standard input\n"
    "  --max-pairs N    n_p max for this run (default: the model's, 35)\n"
    "  --json           machine-readable output (keys: volumes, checked_pairs, pairs, overflow)\n"
    "  --help           this text\n";

std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

std::string vec(const Eigen::Vector3d& v) {
  std::string s;
  s.reserve(48);
  s.append(1, '[')
      .append(num(v.x()))
      .append(", ")
      .append(num(v.y()))
      .append(", ")
      .append(num(v.z()))
      .append(1, ']');
  return s;
}

bool parseQ(const std::string& text, int nv, model::VectorX& q, std::string& err) {
  std::vector<double> vals;
  std::string tok;
  std::string norm = text;
  for (char& c : norm)
    if (c == ',' || c == '\t') c = ' ';
  std::istringstream s(norm);
  while (s >> tok) {
    try {
      std::size_t used = 0;
      const double x = std::stod(tok, &used);
      if (used != tok.size() || !std::isfinite(x)) throw std::invalid_argument(tok);
      vals.push_back(x);
    } catch (const std::exception&) {
      err = "--q: '" + tok + "' is not a finite number";
      return false;
    }
  }
  if (static_cast<int>(vals.size()) != nv) {
    err = "--q: expected " + std::to_string(nv) + " values (the model's movable joints), got " +
          std::to_string(vals.size());
    return false;
  }
  q = Eigen::Map<model::VectorX>(vals.data(), nv);
  return true;
}

}  // namespace

int inspectDistancesMain(int argc, char** argv) {
  std::string robot, qtext;
  bool json = false, have_q = false;
  int max_pairs = -1;
  try {
    ArgReader args(argc, argv);
    while (args.next()) {
      if (args.isHelp()) {
        std::cout << kUsage;
        return 0;
      } else if (args.is("--robot")) {
        robot = args.value();
      } else if (args.is("--q")) {
        qtext = args.value();
        have_q = true;
      } else if (args.is("--json")) {
        json = true;
      } else if (args.is("--max-pairs")) {
        max_pairs = static_cast<int>(args.whole());
        if (max_pairs < 1 || max_pairs > kMaxReportedPairs)
          throw UsageError("--max-pairs must be an integer in [1, " +
                           std::to_string(kMaxReportedPairs) + "]");
      } else {
        args.unknown();
      }
    }
  } catch (const UsageError& e) {
    std::cerr << "tauguard inspect distances: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (robot.empty()) {
    std::cerr << "tauguard inspect distances: --robot is required\n" << kUsage;
    return 2;
  }
  RobotSetup setup;
  try {
    setup = loadRobot(robot);
  } catch (const std::exception& e) {
    std::cerr << "tauguard inspect distances: " << e.what() << "\n";
    return 1;
  }
  if (max_pairs > 0) setup.collision.options.max_pairs = max_pairs;
  const model::Model& model = setup.model;
  const CollisionModel& cm = setup.collision;

  std::vector<model::VectorX> qs;
  std::string err;
  if (!have_q) {
    qs.push_back(model::VectorX::Zero(model.nv));
  } else if (qtext == "-") {
    std::string line;
    int lineno = 0;
    while (std::getline(std::cin, line)) {
      ++lineno;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      model::VectorX q;
      if (!parseQ(line, model.nv, q, err)) {
        std::cerr << "tauguard inspect distances: stdin line " << lineno << ": " << err << "\n";
        return 2;
      }
      qs.push_back(q);
    }
  } else {
    // The command line's --q: comma-separated, strictly (an empty item such as `1,,2` or a
    // non-finite value is an error); a wrong count is a usage error (exit 2).
    try {
      const std::vector<double> v = parseNumberList(qtext, "--q");
      if (static_cast<int>(v.size()) != model.nv)
        throw UsageError("--q: expected " + std::to_string(model.nv) +
                         " values (the model's movable joints), got " + std::to_string(v.size()));
      qs.push_back(Eigen::Map<const model::VectorX>(v.data(), model.nv));
    } catch (const UsageError& e) {
      std::cerr << "tauguard inspect distances: " << e.what() << "\n" << kUsage;
      return 2;
    }
  }

  CollisionData data(model, cm);
  std::ostringstream out;
  if (json) {
    out << "{\n  \"robot\": " << str(model.name) << ",\n  \"urdf\": " << str(setup.urdf_path)
        << ",\n  \"collision_model\": " << str(setup.collision_path) << ",\n  \"volumes\": [";
    for (std::size_t i = 0; i < cm.volumes.size(); ++i) {
      const Volume& v = cm.volumes[i];
      out << (i ? "," : "") << "\n    {\"name\": " << str(v.name)
          << ", \"link\": " << str(model.links[static_cast<std::size_t>(v.link)].name)
          << ", \"type\": " << str(volumeTypeName(v.type)) << "}";
    }
    out << "\n  ],\n  \"checked_pairs\": " << cm.pairs.size()
        << ",\n  \"candidate_pairs\": " << cm.candidate_pairs
        << ",\n  \"excluded_adjacent\": " << cm.excluded_adjacent
        << ",\n  \"excluded_disabled\": " << cm.excluded_disabled
        << ",\n  \"max_pairs\": " << cm.options.max_pairs
        << ",\n  \"reporting_distance\": " << num(cm.options.reportingDistance())
        << ",\n  \"configurations\": [";
  } else {
    out << "robot " << model.name << " (" << setup.urdf_path << ")\n"
        << "collision model: " << cm.source << "\n"
        << cm.volumes.size() << " volumes, " << cm.pairs.size() << " checked pairs ("
        << cm.candidate_pairs << " on different links; excluded " << cm.excluded_adjacent
        << " adjacent, " << cm.excluded_disabled << " disabled)\n"
        << "reporting distance " << cm.options.reportingDistance() << " m, n_p max "
        << cm.options.max_pairs << "\n";
  }
  for (std::size_t c = 0; c < qs.size(); ++c) {
    const DistanceReport& rep = computeDistances(model, cm, data, qs[c]);
    auto linkName = [&](int l) { return model.links[static_cast<std::size_t>(l)].name; };
    auto volName = [&](int v) { return cm.volumes[static_cast<std::size_t>(v)].name; };
    if (json) {
      out << (c ? "," : "") << "\n    {\n      \"q\": [";
      for (int k = 0; k < model.nv; ++k) out << (k ? ", " : "") << num(qs[c][k]);
      out << "],\n      \"pairs\": [";
      for (int i = 0; i < rep.num_pairs; ++i) {
        const ContactPair& p = rep.pairs[static_cast<std::size_t>(i)];
        out << (i ? "," : "") << "\n        {\"link_a\": " << str(linkName(p.link_a))
            << ", \"link_b\": " << str(linkName(p.link_b))
            << ", \"volume_a\": " << str(volName(p.volume_a))
            << ", \"volume_b\": " << str(volName(p.volume_b))
            << ", \"distance\": " << num(p.distance) << ", \"point_a\": " << vec(p.point_a)
            << ", \"point_b\": " << vec(p.point_b) << ", \"normal\": " << vec(p.normal) << "}";
      }
      out << (rep.num_pairs ? "\n      " : "") << "],\n      \"in_range\": " << rep.in_range
          << ",\n      \"overflow\": " << rep.overflow
          << ",\n      \"cutoff_distance\": " << num(rep.cutoff_distance)
          << ",\n      \"exact_checked\": " << rep.exact_checked << "\n    }";
    } else {
      out << "\nq = [";
      for (int k = 0; k < model.nv; ++k) out << (k ? ", " : "") << num(qs[c][k]);
      out << "]\n"
          << rep.num_pairs << " pairs reported (" << rep.in_range << " in range, overflow "
          << rep.overflow << ", " << rep.exact_checked << " exact distances)\n";
      char line[512];
      for (int i = 0; i < rep.num_pairs; ++i) {
        const ContactPair& p = rep.pairs[static_cast<std::size_t>(i)];
        std::snprintf(line, sizeof line,
                      "  %2d  %-22s %-22s d = %+8.4f m  e = [%+.3f %+.3f %+.3f]\n", i,
                      volName(p.volume_a).c_str(), volName(p.volume_b).c_str(), p.distance,
                      p.normal.x(), p.normal.y(), p.normal.z());
        out << line;
      }
    }
  }
  if (json) {
    // Top-level `pairs` / `overflow` are those of the first configuration (DESIGN §7 keys).
    const DistanceReport& rep = computeDistances(model, cm, data, qs.front());
    out << "\n  ],\n  \"pairs\": [";
    for (int i = 0; i < rep.num_pairs; ++i) {
      const ContactPair& p = rep.pairs[static_cast<std::size_t>(i)];
      out << (i ? "," : "")
          << "\n    {\"link_a\": " << str(model.links[static_cast<std::size_t>(p.link_a)].name)
          << ", \"link_b\": " << str(model.links[static_cast<std::size_t>(p.link_b)].name)
          << ", \"volume_a\": " << str(cm.volumes[static_cast<std::size_t>(p.volume_a)].name)
          << ", \"volume_b\": " << str(cm.volumes[static_cast<std::size_t>(p.volume_b)].name)
          << ", \"distance\": " << num(p.distance) << ", \"point_a\": " << vec(p.point_a)
          << ", \"point_b\": " << vec(p.point_b) << ", \"normal\": " << vec(p.normal) << "}";
    }
    out << (rep.num_pairs ? "\n  " : "") << "],\n  \"overflow\": " << rep.overflow << "\n}\n";
  }
  std::cout << out.str();
  return 0;
}

}  // namespace tauguard::collision
