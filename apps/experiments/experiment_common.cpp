#include "apps/experiments/experiment_common.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "apps/launch/run_record.hpp"
#include "services/common/json_writer.hpp"

namespace tauguard::experiments {

bool ExperimentResult::passed() const {
  for (const auto& c : checks)
    if (!c.passed) return false;
  return true;
}

const char* claimStatusName(ClaimStatus s) {
  switch (s) {
    case ClaimStatus::Reproduced:
      return "reproduced";
    case ClaimStatus::Approximated:
      return "approximated";
    case ClaimStatus::NotReproduced:
      return "not reproduced";
  }
  return "?";
}

std::string fmt(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

void writeTable(const OutputOptions& o, const std::string& name, const Table& t,
                ExperimentResult& r) {
  if (o.dir.empty()) return;
  std::filesystem::create_directories(o.dir);
  const std::string path = o.dir + "/" + name;
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  for (std::size_t k = 0; k < t.columns.size(); ++k) out << (k ? "," : "") << t.columns[k];
  out << "\n";
  char buf[40];
  for (const auto& row : t.rows) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%.9g", row[k]);
      out << (k ? "," : "") << buf;
    }
    out << "\n";
  }
  r.files.push_back(path);
}

std::string gnuplotHeader(int width, int height) {
  return "set datafile separator ','\nset terminal pngcairo size " + std::to_string(width) + "," +
         std::to_string(height) +
         " font ',10'\nset grid\nset key outside right\nset datafile missing 'nan'\n";
}

bool plot(const OutputOptions& o, const std::string& stem, const std::string& script,
          const std::vector<std::string>& pngs, ExperimentResult& r) {
  if (o.dir.empty() || !o.plots) return true;
  const std::string path = o.dir + "/" + stem + ".gp";
  const bool ok = cli::runGnuplot(path, "cd '" + o.dir + "'\n" + script);
  r.files.push_back(path);
  for (const auto& p : pngs) {
    if (ok) r.files.push_back(o.dir + "/" + p);
    if (ok) r.plots.push_back(p);
  }
  return ok;
}

void printHuman(std::ostream& out, const ExperimentResult& r) {
  out << "== " << r.name << ": " << r.title << " [" << r.mode << "]\n";
  std::size_t w = 10;
  for (const auto& m : r.metrics) w = std::max(w, m.name.size());
  for (const auto& m : r.metrics) {
    std::string line = "  " + m.name + std::string(w - m.name.size() + 2, ' ') + fmt(m.value, 5) +
                       (m.unit.empty() ? "" : " " + m.unit);
    if (!m.paper.empty())
      line += std::string(line.size() < 48 ? 48 - line.size() : 1, ' ') + "paper: " + m.paper;
    out << line << "\n";
  }
  for (const auto& c : r.checks)
    out << "  [" << (c.passed ? "PASS" : "FAIL") << "] " << c.name << " (" << c.detail << ")\n";
  for (const auto& c : r.claims) {
    out << "  paper claim, " << claimStatusName(c.status) << ": " << c.claim
        << " (measured: " << c.measured << ")\n";
    if (!c.why.empty()) out << "    why: " << c.why << "\n";
  }
  for (const auto& f : r.files) out << "  wrote " << f << "\n";
}

namespace {
void jsonOne(JsonWriter& j, const ExperimentResult& r) {
  j.beginObject();
  j.key("name").value(r.name);
  j.key("title").value(r.title);
  j.key("mode").value(r.mode);
  j.key("passed").value(r.passed());
  j.key("metrics").beginObject();
  for (const auto& m : r.metrics) {
    j.key(m.name).beginObject();
    j.key("value").value(m.value);
    j.key("unit").value(m.unit);
    j.key("paper").value(m.paper);
    j.endObject();
  }
  j.endObject();
  j.key("checks").beginArray();
  for (const auto& c : r.checks) {
    j.beginObject();
    j.key("name").value(c.name);
    j.key("passed").value(c.passed);
    j.key("detail").value(c.detail);
    j.endObject();
  }
  j.endArray();
  j.key("claims").beginArray();
  for (const auto& c : r.claims) {
    j.beginObject();
    j.key("claim").value(c.claim);
    j.key("status").value(claimStatusName(c.status));
    j.key("measured").value(c.measured);
    j.key("why").value(c.why);
    j.endObject();
  }
  j.endArray();
  j.key("files").strings(r.files);
  j.endObject();
}
}  // namespace

void printJson(std::ostream& out, const std::vector<ExperimentResult>& results, bool as_list) {
  JsonWriter j(out);
  if (as_list) {
    j.beginObject();
    bool all = true;
    for (const auto& r : results) all = all && r.passed();
    j.key("passed").value(all);
    j.key("experiments").beginArray();
    for (const auto& r : results) jsonOne(j, r);
    j.endArray();
    j.endObject();
  } else {
    jsonOne(j, results.front());
  }
  out << "\n";
}

std::string reportMarkdown(const std::vector<ExperimentResult>& results) {
  std::ostringstream md;
  md << "# tauguard: the paper's experiments, measured\n\n"
     << "Dietrich, Wimböck, Albu-Schäffer, Hirzinger, *Integration of Reactive, Torque-Based "
        "Self-Collision Avoidance Into a "
        "Task Hierarchy*, IEEE T-RO 2012. Generated by `tauguard experiment all`; every number "
        "below is measured in this run.\n\n"
     << "| experiment | paper | mode | checks |\n|---|---|---|---|\n";
  for (const auto& r : results) {
    int ok = 0;
    for (const auto& c : r.checks) ok += c.passed;
    md << "| [" << r.name << "](#" << r.name << ") | " << r.title << " | " << r.mode << " | " << ok
       << "/" << r.checks.size() << (r.passed() ? " pass" : " **FAIL**") << " |\n";
  }
  for (const auto& r : results) {
    md << "\n## " << r.name << "\n\n**" << r.title << "** (" << r.mode << ")\n\n";
    md << "| metric | measured | paper |\n|---|---|---|\n";
    for (const auto& m : r.metrics)
      md << "| `" << m.name << "` | " << fmt(m.value, 5) << (m.unit.empty() ? "" : " " + m.unit)
         << " | " << m.paper << " |\n";
    md << "\n";
    for (const auto& c : r.checks)
      md << "- " << (c.passed ? "✅" : "❌") << " " << c.name << " — " << c.detail << "\n";
    if (!r.claims.empty()) {
      md << "\n| paper claim | measured | verdict |\n|---|---|---|\n";
      for (const auto& c : r.claims)
        md << "| " << c.claim << " | " << c.measured << " | **" << claimStatusName(c.status) << "**"
           << (c.why.empty() ? "" : ": " + c.why) << " |\n";
    }
    md << "\n" << r.discussion << "\n\n";
    for (const auto& p : r.plots)
      md << "![" << r.name << " " << p << "](" << r.name << "/" << p << ")\n\n";
  }
  return md.str();
}

}  // namespace tauguard::experiments
