#include "experiments/experiment_command.hpp"

#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "experiments/experiment_common.hpp"
#include "experiments/fig8.hpp"
#include "experiments/humanoid.hpp"
#include "experiments/planar3.hpp"

namespace tauguard::experiments {

namespace {

constexpr const char* kUsage = "usage: tauguard experiment <fig8|planar3|exp1|exp2|exp3|all> [--inproc] [--out DIR] [--json] [--no-plots]\n";
constexpr const char* kHelp =
    "The paper's experiments and figures (Dietrich et al., T-RO 2012), each printing its metrics next to the\n"
    "paper's, checking the properties the paper claims, and writing CSV, gnuplot scripts and PNG plots.\n"
    "  fig8      transition shapes N_des(z), dN/dz for N'max = 2, 5, 20 (Fig. 8); pure computation\n"
    "  planar3   planar 3-link arm, singularity avoidance over a Cartesian impedance, shaped vs classical\n"
    "            projection (Sec. III-G, Figs. 10-12); pure simulation, no processes\n"
    "  exp1      Exp. #1 on justin19: left arm thrown onto the right arm, zeta = 0, 0.7, 1.0, 1.3 (Table I, Fig. 6)\n"
    "  exp2      Exp. #2 (Table III #2, Figs. 13, 14)   [not implemented yet]\n"
    "  exp3      Exp. #3 (Table III #3, Fig. 17)        [not implemented yet]\n"
    "  all       every experiment above that can run, plus report.md comparing each figure with the paper\n"
    "  --inproc     run exp1..3 in one process (services/pipeline); required for now: the multi-process\n"
    "               lockstep variant is not available yet (exit code 3)\n"
    "  --out DIR    output folder (default out/experiment-<name>-<date>-<time>); `all` writes DIR/<name>/...\n"
    "  --json       print the metrics as JSON on stdout (one object; `all`: {passed, experiments: [...]})\n"
    "  --no-plots   skip gnuplot\n"
    "Exit codes: 0 every check passed, 1 a check failed or the run failed, 2 bad usage, 3 mode not available.\n";

struct Entry {
  std::string name;
  bool humanoid;     ///< needs the robot: --inproc (the services variant is not available)
  bool implemented;
  std::function<ExperimentResult(const OutputOptions&)> run;
};

std::vector<Entry> entries() {
  return {{"fig8", false, true, runFig8},
          {"planar3", false, true, runPlanar3},
          {"exp1", true, true, runExp1},
          {"exp2", true, false, nullptr},
          {"exp3", true, false, nullptr}};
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
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage << kHelp;
      return 0;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--inproc") {
      inproc = true;
    } else if (a == "--no-plots") {
      plots = false;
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
      std::cerr << "tauguard experiment: one experiment at a time ('" << name << "', '" << a << "')\n" << kUsage;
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
  std::ostream& human = json ? std::cerr : std::cout;
  std::vector<ExperimentResult> results;
  std::vector<std::string> skipped;
  for (const auto& e : todo) {
    if (!e.implemented) {
      const std::string why = e.name + ": not implemented yet";
      if (name != "all") {
        std::cerr << "tauguard experiment: " << why << "\n";
        return 3;
      }
      skipped.push_back(why);
      continue;
    }
    if (e.humanoid && !inproc) {
      const std::string why = e.name + ": only --inproc is available (the multi-process lockstep variant is not implemented yet)";
      if (name != "all") {
        std::cerr << "tauguard experiment: " << why << "\n";
        return 3;
      }
      skipped.push_back(why);
      continue;
    }
    OutputOptions o;
    o.dir = name == "all" ? out + "/" + e.name : out;
    o.plots = plots;
    try {
      results.push_back(e.run(o));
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
