#include "inspect_model.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"
#include "services/model/dynamics.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"

namespace tauguard::cli {
namespace {

constexpr const char* kUsage =
    "usage: tauguard inspect model <urdf> [--q a,b,... | --q -] [--dq a,b,...] [--frame LINK] "
    "[--json]\n";
constexpr const char* kHelp =
    "Loads a URDF into tauguard's rigid-body model and prints its joints, limits and total mass.\n"
    "With a configuration, also the mass matrix M(q), gravity torques g(q), Coriolis torques c(q, "
    "dq)\n"
    "and, with --frame, the world pose and 6 x n Jacobian ([linear; angular], world axes) of a "
    "link.\n\n"
    "  --q a,b,...   joint positions, one per movable joint in the model's order [rad, m]\n"
    "  --q -         read configurations from standard input, one per line: q then dq (2n "
    "numbers,\n"
    "                separated by spaces or commas; n numbers mean dq = 0)\n"
    "  --dq a,b,...  joint velocities for --q (default 0)\n"
    "  --frame LINK  a link name; its pose and Jacobian at each configuration\n"
    "  --json        machine-readable output (keys documented in the README)\n";

struct Options {
  std::string urdf;
  std::string q_text, dq_text, frame;
  bool q_stdin = false, json = false;
};

struct State {
  Eigen::VectorXd q, dq;
};

Eigen::VectorXd toVector(const std::vector<double>& v, int n, const std::string& what) {
  if (static_cast<int>(v.size()) != n)
    throw UsageError(what + ": expected " + std::to_string(n) +
                     " values (the model's movable joints), got " + std::to_string(v.size()));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), n);
}

std::vector<State> readStates(const Options& o, int n) {
  std::vector<State> states;
  if (o.q_stdin) {
    std::string line;
    int lineno = 0;
    while (std::getline(std::cin, line)) {
      ++lineno;
      for (char& ch : line)
        if (ch == ',' || ch == '\t') ch = ' ';
      std::istringstream in(line);
      std::vector<double> v;
      std::string tok;
      while (in >> tok) {
        std::size_t used = 0;
        double x = 0;
        try {
          x = std::stod(tok, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != tok.size())
          throw UsageError("standard input line " + std::to_string(lineno) + ": '" + tok +
                           "' is not a number");
        if (!std::isfinite(x))
          throw UsageError("standard input line " + std::to_string(lineno) + ": '" + tok +
                           "' is not a finite number");
        v.push_back(x);
      }
      if (v.empty()) continue;
      if (static_cast<int>(v.size()) != n && static_cast<int>(v.size()) != 2 * n)
        throw UsageError("standard input line " + std::to_string(lineno) + ": expected " +
                         std::to_string(n) + " (q) or " + std::to_string(2 * n) +
                         " (q then dq) numbers, got " + std::to_string(v.size()));
      State s{Eigen::Map<Eigen::VectorXd>(v.data(), n), Eigen::VectorXd::Zero(n)};
      if (static_cast<int>(v.size()) == 2 * n) s.dq = Eigen::Map<Eigen::VectorXd>(v.data() + n, n);
      states.push_back(s);
    }
  } else if (!o.q_text.empty()) {
    State s{toVector(parseNumberList(o.q_text, "--q"), n, "--q"), Eigen::VectorXd::Zero(n)};
    if (!o.dq_text.empty()) s.dq = toVector(parseNumberList(o.dq_text, "--dq"), n, "--dq");
    states.push_back(s);
  } else if (!o.dq_text.empty()) {
    throw UsageError("--dq needs --q");
  }
  return states;
}

const char* typeName(const model::JointInfo& j) {
  if (j.type == model::JointType::Prismatic) return "prismatic";
  return j.continuous ? "continuous" : "revolute";
}

void printHuman(const model::Model& m, const std::vector<State>& states, int frame) {
  std::printf("robot %s (%s)\n", m.name.c_str(), m.source.c_str());
  std::printf("DOF %d, links %zu, total mass %.4f kg (%.4f kg on the fixed base)\n", m.nv,
              m.links.size(), m.totalMass(), m.baseMass);
  std::printf("%-4s %-28s %-10s %12s %12s %10s %10s %s\n", "#", "joint", "type", "lower", "upper",
              "velocity", "effort", "parent");
  for (int k = 0; k < m.nv; ++k) {
    const auto& j = m.joints[k];
    std::printf(
        "%-4d %-28s %-10s %12.4f %12.4f %10.3f %10.3f %s%s\n", k, j.name.c_str(), typeName(j),
        j.lower, j.upper, j.velocity_limit, j.effort_limit,
        m.parent[k] < 0 ? "(base)" : m.joints[m.parent[k]].name.c_str(),
        j.mimic.empty() ? "" : ("  mimics " + j.mimic + " (modelled as independent)").c_str());
  }
  for (const auto& w : m.warnings) std::printf("warning: %s\n", w.c_str());
  model::Data data(m);
  Eigen::IOFormat fmt(6, 0, " ", "\n", "  ", "");
  for (const auto& s : states) {
    model::computeAll(m, data, s.q, s.dq);
    std::cout << "\nq  = " << s.q.transpose().format(Eigen::IOFormat(6, 0, " ")) << "\n";
    std::cout << "dq = " << s.dq.transpose().format(Eigen::IOFormat(6, 0, " ")) << "\n";
    std::cout << "M(q) [kg m^2]:\n" << data.M.format(fmt) << "\n";
    std::cout << "g(q) [Nm]: " << data.g.transpose().format(Eigen::IOFormat(6, 0, " ")) << "\n";
    std::cout << "c(q, dq) [Nm]: " << data.c.transpose().format(Eigen::IOFormat(6, 0, " ")) << "\n";
    if (frame >= 0) {
      const model::SE3 X = model::linkPlacement(m, data, frame);
      model::Matrix6X J(6, m.nv);
      model::linkJacobian(m, data, frame, J);
      std::cout << "frame " << m.links[frame].name << " position [m]: " << X.p.transpose()
                << "\nrotation:\n"
                << X.R.format(fmt) << "\nJacobian [linear; angular], world axes:\n"
                << J.format(fmt) << "\n";
    }
  }
}

void printJson(const model::Model& m, const std::vector<State>& states, int frame) {
  JsonWriter w(std::cout);
  w.beginObject();
  w.key("robot").value(m.name).key("file").value(m.source).key("dof").value(m.nv);
  w.key("total_mass").value(m.totalMass()).key("base_mass").value(m.baseMass);
  w.key("joints").strings(m.jointNames());
  w.key("joint_limits").beginArray();
  for (const auto& j : m.joints) {
    w.beginObject().key("name").value(j.name).key("type").value(typeName(j));
    w.key("lower").value(j.lower).key("upper").value(j.upper);
    w.key("velocity").value(j.velocity_limit).key("effort").value(j.effort_limit);
    if (!j.mimic.empty()) w.key("mimic").value(j.mimic);
    w.endObject();
  }
  w.endArray();
  w.key("warnings").strings(m.warnings);
  w.key("configurations").beginArray();
  model::Data data(m);
  model::Matrix6X J(6, m.nv);
  for (const auto& s : states) {
    model::computeAll(m, data, s.q, s.dq);
    w.beginObject();
    w.key("q").vector(s.q).key("dq").vector(s.dq);
    w.key("mass_matrix")
        .matrix(data.M)
        .key("gravity")
        .vector(data.g)
        .key("coriolis")
        .vector(data.c);
    if (frame >= 0) {
      const model::SE3 X = model::linkPlacement(m, data, frame);
      model::linkJacobian(m, data, frame, J);
      w.key("frame").beginObject().key("name").value(m.links[frame].name);
      w.key("position")
          .vector(X.p)
          .key("rotation")
          .matrix(X.R)
          .key("jacobian")
          .matrix(J)
          .endObject();
    }
    w.endObject();
  }
  w.endArray();
  w.endObject();
  std::cout << "\n";
}

}  // namespace

int inspectModelMain(int argc, char** argv) {
  Options o;
  try {
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage << "\n" << kHelp;
        return 0;
      } else if (a == "--json") {
        o.json = true;
      } else if (a == "--q") {
        o.q_text = args.value();
        if (o.q_text == "-") {
          o.q_stdin = true;
          o.q_text.clear();
        }
      } else if (a == "--dq") {
        o.dq_text = args.value();
      } else if (a == "--frame") {
        o.frame = args.value();
      } else if (!a.empty() && a[0] == '-') {
        args.unknown();
      } else if (o.urdf.empty()) {
        o.urdf = a;
      } else {
        throw UsageError("unexpected argument " + a);
      }
    }
    if (o.urdf.empty()) throw UsageError("missing <urdf>");
    if (o.q_stdin && !o.dq_text.empty())
      throw UsageError("--dq cannot be combined with --q - (give dq on each line)");
    const model::Model m = model::loadUrdfFile(o.urdf);
    int frame = -1;
    if (!o.frame.empty()) {
      frame = m.linkIndex(o.frame);
      if (frame < 0) throw UsageError("--frame: " + o.urdf + " has no link '" + o.frame + "'");
    }
    const std::vector<State> states = readStates(o, m.nv);
    if (o.json)
      printJson(m, states, frame);
    else
      printHuman(m, states, frame);
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "tauguard inspect model: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const model::ModelError& e) {
    std::cerr << "tauguard inspect model: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::cli
