#include "apps/experiments/experiment_command.hpp"

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "apps/experiments/experiment_common.hpp"
#include "apps/experiments/fig8.hpp"
#include "apps/experiments/humanoid.hpp"
#include "apps/experiments/planar3.hpp"
#include "apps/launch/security_setup.hpp"

namespace tauguard::experiments {

namespace {

constexpr const char* kUsage =
    "usage: tauguard experiment <fig8|planar3|exp1|exp2|exp3|all> [--inproc] [--domain N] [--out "
    "DIR] [--security DIR | --insecure] [--json] [--no-plots]\n";
constexpr const char* kHelp =
    "The paper's experiments and figures (Dietrich et al., T-RO 2012), each printing its metrics "
    "next to the\n"
    "paper's, checking the properties the paper claims, and writing CSV, gnuplot scripts and PNG "
    "plots.\n"
    "  fig8      transition shapes N_des(z), dN/dz for N'max = 2, 5, 20 (Fig. 8); pure "
    "computation\n"
    "  planar3   planar 3-link arm, singularity avoidance over a Cartesian impedance, shaped vs "
    "classical\n"
    "            projection (Sec. III-G, Figs. 10-12); pure simulation, no processes\n"
    "  exp1      Exp. #1 on justin19: left arm thrown onto the right arm, zeta = 0, 0.7, 1.0, 1.3 "
    "(Table I, Fig. 6)\n"
    "  exp2      Exp. #2 on justin19: the right TCP 0.8 m past the left hand and back (Table III "
    "#2, Figs. 13, 14)\n"
    "  exp3      Exp. #3 on justin19: the right TCP into the left hand, three pairs as three "
    "levels (Table III #3, Fig. 17)\n"
    "  all       every experiment above that can run, plus report.md comparing each figure with "
    "the paper\n"
    "  --inproc     run exp1..3 in one process (apps/pipeline). Default: the real processes in "
    "lockstep\n"
    "               (tauguard_sim_bridge --lockstep, tauguard_collision_server, "
    "tauguard_controller --lockstep)\n"
    "               on a private DDS domain, recorded over DDS (exp1: the bridge with "
    "--lock-joints and --dq0)\n"
    "  --domain N   DDS domain of the multi-process runs (default 150 + pid % 50)\n"
    "  --bin DIR    folder of the tauguard_* programs (default: next to this executable)\n"
    "  --out DIR    output folder (default out/experiment-<name>-<date>-<time>); `all` writes "
    "DIR/<name>/...\n"
    "  --json       print the metrics as JSON on stdout (one object; `all`: {passed, experiments: "
    "[...]})\n"
    "  --no-plots   skip gnuplot\n"
    "Exit codes: 0 every check passed, 1 a check failed or the run failed, 2 bad usage, 3 mode not "
    "available\n"
    "(no experiment lacks a mode at present).\n";

struct Entry {
  std::string name;
  bool humanoid;  ///< runs the robot: inproc or services
  bool services;  ///< the multi-process variant exists
  std::function<ExperimentResult(const OutputOptions&, const RunMode&)> run;
};

std::vector<Entry> entries() {
  auto pure = [](ExperimentResult (*f)(const OutputOptions&)) {
    return [f](const OutputOptions& o, const RunMode&) { return f(o); };
  };
  return {
      {"fig8", false, false, pure(runFig8)},
      {"planar3", false, false, pure(runPlanar3)},
      {"exp1", true, true, [](const OutputOptions& o, const RunMode& m) { return runExp1(o, m); }},
      {"exp2", true, true, [](const OutputOptions& o, const RunMode& m) { return runExp2(o, m); }},
      {"exp3", true, true, [](const OutputOptions& o, const RunMode& m) { return runExp3(o, m); }}};
}

std::string defaultOut(const std::string& name) {
  char buf[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
  return "out/experiment-" + name + "-" + buf;
}

}  // namespace

int experimentMain(int argc, char** argv) {
  std::string name, out;
  bool json = false, inproc = false, plots = true;
  RunMode mode;
  launch::SecurityChoice security;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage << kHelp << launch::securityOptionsHelp();
      return 0;
    } else if (a == "--insecure") {
      security.insecure = true;
    } else if (a == "--security") {
      if (i + 1 >= argc) {
        std::cerr << "tauguard experiment: --security needs a folder\n" << kUsage;
        return 2;
      }
      security.dir = argv[++i];
    } else if (a == "--json") {
      json = true;
    } else if (a == "--inproc") {
      inproc = true;
    } else if (a == "--no-plots") {
      plots = false;
    } else if (a == "--domain" || a == "--bin") {
      if (i + 1 >= argc) {
        std::cerr << "tauguard experiment: " << a << " needs a value\n" << kUsage;
        return 2;
      }
      const std::string v = argv[++i];
      if (a == "--bin") {
        mode.bin_dir = v;
        continue;
      }
      char* end = nullptr;
      const long dom = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || dom < 0 || dom > 232) {
        std::cerr << "tauguard experiment: --domain must be in 0..232\n" << kUsage;
        return 2;
      }
      mode.domain = static_cast<int>(dom);
    } else if (a == "--out") {
      if (i + 1 >= argc) {
        std::cerr << "tauguard experiment: --out needs a folder\n" << kUsage;
        return 2;
      }
      out = argv[++i];
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "tauguard experiment: unknown option '" << a << "'\n" << kUsage;
      return 2;
    } else if (name.empty()) {
      name = a;
    } else {
      std::cerr << "tauguard experiment: one experiment at a time ('" << name << "', '" << a
                << "')\n"
                << kUsage;
      return 2;
    }
  }
  if (name.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  const auto all = entries();
  std::vector<Entry> todo;
  for (const auto& e : all)
    if (name == "all" || e.name == name) todo.push_back(e);
  if (todo.empty()) {
    std::cerr << "tauguard experiment: unknown experiment '" << name << "'\n" << kUsage;
    return 2;
  }
  if (out.empty()) out = defaultOut(name);
  bool any_services = false;
  for (const auto& e : todo) any_services = any_services || (e.humanoid && !inproc && e.services);
  if (any_services) {  // the processes run with DDS Security unless --insecure
    try {
      mode.security_dir = launch::resolveSecurity(security, "tauguard experiment", std::cerr);
    } catch (const std::exception& ex) {
      std::cerr << "tauguard experiment: " << ex.what() << "\n";
      return 1;
    }
  }
  std::ostream& human = json ? std::cerr : std::cout;
  std::vector<ExperimentResult> results;
  std::vector<std::string> skipped, notes;
  for (const auto& e : todo) {
    if (e.humanoid && !inproc && !e.services) {
      const std::string why =
          e.name + ": the multi-process mode cannot reproduce its set-up; run it with --inproc";
      if (name != "all") {
        std::cerr << "tauguard experiment: " << why << "\n";
        return 3;
      }
      human << "-- " << why << ": `all` runs it in process\n";
      notes.push_back(e.name +
                      " ran in process: the multi-process mode cannot reproduce its set-up");
    }
    OutputOptions o;
    o.dir = name == "all" ? out + "/" + e.name : out;
    o.plots = plots;
    try {
      RunMode m = mode;
      m.services = e.humanoid && !inproc && e.services;
      results.push_back(e.run(o, m));
    } catch (const std::exception& ex) {
      std::cerr << "tauguard experiment " << e.name << ": " << ex.what() << "\n";
      return 1;
    }
    printHuman(human, results.back());
  }
  for (const auto& s : skipped) human << "-- skipped " << s << "\n";
  if (name == "all") {
    std::filesystem::create_directories(out);
    std::string md = reportMarkdown(results);
    if (!notes.empty()) {
      md += "\n## Notes\n\n";
      for (const auto& s : notes) md += "- " + s + "\n";
    }
    if (!skipped.empty()) {
      md += "\n## Not run\n\n";
      for (const auto& s : skipped) md += "- " + s + "\n";
    }
    std::ofstream(out + "/report.md") << md;
    human << "wrote " << out << "/report.md\n";
  }
  if (json) printJson(std::cout, results, name == "all");
  bool ok = true;
  for (const auto& r : results) ok = ok && r.passed();
  return ok ? 0 : 1;
}

}  // namespace tauguard::experiments
