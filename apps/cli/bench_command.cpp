#include "bench_command.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <iostream>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "apps/bench/left_out.hpp"
#include "services/common/cli_args.hpp"
#include "services/common/json_writer.hpp"

namespace tauguard::cli {
namespace {

constexpr const char* kUsage =
    "usage: tauguard bench [--json] [--filter REGEX] [--repetitions N] [--min-time SECONDS]\n";
constexpr const char* kHelp =
    "Runs every benchmark built into tauguard (model update vs MuJoCo, distance query vs naive "
    "FCL,\n"
    "controller step, ...), each repeated N times (default 5), and prints the median per run.\n"
    "  --json            a list of {name, median_ns, mean_ns, stddev_ns, repetitions, iterations, "
    "counters}\n"
    "  --filter REGEX    only benchmarks whose name matches (Google Benchmark's "
    "--benchmark_filter)\n"
    "  --list            list the benchmark names and exit\n"
    "Rows that need a third-party robot of ../shared/robots (the Panda) are left out, with one "
    "line on\n"
    "standard error, when it is not there (a clone of the project alone). Exit 2 on a usage error "
    "(a bad\n"
    "--filter regular expression), 1 if no benchmark matches or one failed.\n";

struct Result {
  std::string name;
  double median_ns = 0, mean_ns = 0, stddev_ns = 0;
  long iterations = 0;
  int repetitions = 0;
  std::map<std::string, double> counters;
  std::string error;
  double single_ns = 0;  ///< the last repetition's time
  int runs = 0;          ///< repetitions reported
};

double toNs(double t, benchmark::TimeUnit u) {
  switch (u) {
    case benchmark::kNanosecond:
      return t;
    case benchmark::kMicrosecond:
      return t * 1e3;
    case benchmark::kMillisecond:
      return t * 1e6;
    case benchmark::kSecond:
      return t * 1e9;
  }
  return t;
}

/// Collects the aggregates (median, mean, stddev) of each benchmark.
class CollectingReporter : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const std::string name = r.run_name.str();
      Result& res = byName(name);
      if (r.error_occurred) {
        res.error = r.error_message;
        continue;
      }
      if (r.run_type == Run::RT_Iteration) {
        res.iterations = static_cast<long>(r.iterations);
        res.repetitions = static_cast<int>(r.repetitions);
        res.single_ns = toNs(r.GetAdjustedRealTime(), r.time_unit);
        ++res.runs;
        for (const auto& [k, c] : r.counters) res.counters[k] = c.value;
        continue;
      }
      const double t = toNs(r.GetAdjustedRealTime(), r.time_unit);
      if (r.aggregate_name == "median")
        res.median_ns = t;
      else if (r.aggregate_name == "mean")
        res.mean_ns = t;
      else if (r.aggregate_name == "stddev")
        res.stddev_ns = t;
    }
  }
  std::vector<Result> results;

 private:
  Result& byName(const std::string& name) {
    for (auto& r : results)
      if (r.name == name) return r;
    results.push_back({});
    results.back().name = name;
    return results.back();
  }
};

}  // namespace

int benchMain(int argc, char** argv) {
  bool json = false, list = false;
  std::string filter = ".", repetitions = "5", min_time;
  try {
    ArgReader args(argc, argv);
    while (args.next()) {
      const std::string& a = args.arg();
      if (args.isHelp()) {
        std::cout << kUsage << "\n" << kHelp;
        return 0;
      } else if (a == "--json")
        json = true;
      else if (a == "--list")
        list = true;
      else if (a == "--filter") {
        filter = args.value();
        try {
          // Google Benchmark matches with POSIX extended regular expressions; a bad one would
          // only print an error and run nothing.
          std::regex check(filter, std::regex::extended);
        } catch (const std::regex_error& e) {
          throw UsageError("--filter: '" + filter + "' is not a regular expression (" + e.what() +
                           ")");
        }
      } else if (a == "--repetitions") {
        repetitions = args.value();
        if (parseNumberList(repetitions, "--repetitions").front() < 1)
          throw UsageError("--repetitions must be >= 1");
      } else if (a == "--min-time") {
        min_time = args.value();
        if (!(parseNumberList(min_time, "--min-time").front() > 0))
          throw UsageError("--min-time must be > 0");
      } else
        args.unknown();
    }
  } catch (const UsageError& e) {
    std::cerr << "tauguard bench: " << e.what() << "\n" << kUsage;
    return 2;
  }
  std::vector<std::string> args = {"tauguard-bench", "--benchmark_filter=" + filter,
                                   "--benchmark_repetitions=" + repetitions,
                                   "--benchmark_report_aggregates_only=false"};
  if (!min_time.empty()) args.push_back("--benchmark_min_time=" + min_time);
  if (list) args.push_back("--benchmark_list_tests=true");
  std::vector<char*> cargs;
  for (auto& s : args) cargs.push_back(s.data());
  int cargc = static_cast<int>(cargs.size());
  benchmark::Initialize(&cargc, cargs.data());
  if (list) {
    benchmark::RunSpecifiedBenchmarks();
    return 0;
  }
  for (const std::string& line : bench::leftOut()) std::cerr << "tauguard bench: " << line << "\n";
  CollectingReporter reporter;
  const std::size_t n = benchmark::RunSpecifiedBenchmarks(&reporter);
  // One repetition has no aggregates: its own time is the median and the mean (never 0 ns).
  for (auto& r : reporter.results)
    if (r.error.empty() && r.runs == 1 && r.median_ns == 0) r.median_ns = r.mean_ns = r.single_ns;
  if (n == 0) {
    std::cerr << "tauguard bench: no benchmark matches '" << filter << "'\n";
    return 1;
  }
  int failures = 0;
  if (json) {
    JsonWriter w(std::cout);
    w.beginArray();
    for (const auto& r : reporter.results) {
      w.beginObject()
          .key("name")
          .value(r.name)
          .key("median_ns")
          .value(r.median_ns)
          .key("mean_ns")
          .value(r.mean_ns);
      w.key("stddev_ns")
          .value(r.stddev_ns)
          .key("repetitions")
          .value(r.repetitions)
          .key("iterations")
          .value(r.iterations);
      w.key("counters").beginObject();
      for (const auto& [k, v] : r.counters) w.key(k).value(v);
      w.endObject();
      if (!r.error.empty()) w.key("error").value(r.error);
      w.endObject();
    }
    w.endArray();
    std::cout << "\n";
  } else {
    std::printf("%-60s %14s %14s %12s\n", "benchmark", "median [ns]", "mean [ns]", "stddev [ns]");
    for (const auto& r : reporter.results) {
      if (!r.error.empty())
        std::printf("%-60s error: %s\n", r.name.c_str(), r.error.c_str());
      else
        std::printf("%-60s %14.1f %14.1f %12.1f\n", r.name.c_str(), r.median_ns, r.mean_ns,
                    r.stddev_ns);
    }
  }
  for (const auto& r : reporter.results) failures += !r.error.empty();
  return failures ? 1 : 0;
}

}  // namespace tauguard::cli
