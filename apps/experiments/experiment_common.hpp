#pragma once
/// \file
/// What every experiment of `tauguard experiment` produces: named metrics next to the paper's
/// figure, pass/fail checks (the same properties the tests in tests/apps/experiments assert),
/// the paper's claims with a verdict (reproduced, approximated, not reproduced),
/// the files written (CSV, gnuplot scripts, PNGs), and a report section in Markdown.

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace tauguard::experiments {

/// One measured figure and what the paper reports for it.
struct Metric {
  std::string name;  ///< stable key (JSON)
  double value = 0;
  std::string unit;
  std::string paper;  ///< the paper's value or claim ("" if the paper gives none)
};

/// One asserted property.
struct Check {
  std::string name;
  bool passed = false;
  std::string detail;  ///< measured numbers behind the verdict
};

/// How a claim of the paper fares here (docs/experiments.md lists them per experiment).
enum class ClaimStatus { Reproduced, Approximated, NotReproduced };
const char* claimStatusName(ClaimStatus s);  ///< "reproduced" | "approximated" | "not reproduced"

/// One claim of the paper, what was measured for it, and the verdict. A claim not reproduced
/// is not a failed check (the check list asserts what the implementation must satisfy); its
/// \p why gives the analysis.
struct Claim {
  std::string claim;     ///< the paper's statement, with its figure/section
  std::string measured;  ///< the numbers measured here
  ClaimStatus status = ClaimStatus::NotReproduced;
  std::string why;  ///< for approximated / not reproduced: the reason, measured
};

struct ExperimentResult {
  std::string name;  ///< fig8, planar3, exp1, exp2, exp3
  std::string title;
  std::string mode;  ///< pure | inproc | services
  std::vector<Metric> metrics;
  std::vector<Check> checks;
  std::vector<Claim> claims;
  std::vector<std::string> files;  ///< written files (absolute or relative to the cwd)
  std::vector<std::string> plots;  ///< the PNGs among them (file names inside the output folder)
  std::string discussion;          ///< Markdown: measured vs the paper, deviations

  bool passed() const;
  void metric(const std::string& n, double v, const std::string& unit,
              const std::string& paper = "") {
    metrics.push_back({n, v, unit, paper});
  }
  void check(const std::string& n, bool ok, const std::string& detail) {
    checks.push_back({n, ok, detail});
  }
  void check(Check c) { checks.push_back(std::move(c)); }
  void claim(Claim c) { claims.push_back(std::move(c)); }
};

/// Where and whether to write files.
struct OutputOptions {
  std::string dir;    ///< output folder; "" = write nothing (tests)
  bool plots = true;  ///< run gnuplot (pngcairo) on the CSVs
};

/// A column table written as CSV (header line, then rows; %.9g).
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void add(std::vector<double> row) { rows.push_back(std::move(row)); }
};

/// Writes \p t to dir/name and records it in \p r. \throws std::runtime_error on I/O failure.
void writeTable(const OutputOptions& o, const std::string& name, const Table& t,
                ExperimentResult& r);
/// Writes dir/<stem>.gp, runs gnuplot, records the script and the PNGs (\p pngs, file names)
/// in \p r. Returns false if gnuplot failed (the reason is on stderr).
bool plot(const OutputOptions& o, const std::string& stem, const std::string& script,
          const std::vector<std::string>& pngs, ExperimentResult& r);
/// gnuplot preamble: CSV separator, pngcairo terminal of the given size, grid.
std::string gnuplotHeader(int width = 1000, int height = 700);

/// Human-readable summary (metrics table and checks).
void printHuman(std::ostream& out, const ExperimentResult& r);
/// One JSON object: name, title, mode, passed, metrics {name: {value, unit, paper}}, checks, files.
void printJson(std::ostream& out, const std::vector<ExperimentResult>& results, bool as_list);
/// The report page (Markdown, PNGs embedded by relative path) for all results.
std::string reportMarkdown(const std::vector<ExperimentResult>& results);

/// Formats a number with \p digits significant digits.
std::string fmt(double v, int digits = 4);

}  // namespace tauguard::experiments
