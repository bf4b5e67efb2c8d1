#pragma once
/// \file
/// Command-line helpers shared by the tauguard subcommands.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace tauguard {

/// A usage error: printed with the subcommand's usage line, exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "a,b,,c" -> {a, b, c}: the non-empty items of a comma-separated list (names, topics).
inline std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    if (comma > start) out.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

/// Parses "a,b,c" into numbers; \p what names the option in messages.
inline std::vector<double> parseNumberList(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find(',', start);
    const std::string item =
        text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw UsageError(what + ": '" + item + "' is not a number");
    if (!std::isfinite(v)) throw UsageError(what + ": '" + item + "' is not a finite number");
    values.push_back(v);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return values;
}

/// Takes the options one group owns (DDS, real-time) out of argv, leaving the others in order
/// for the command's own parsing. \p take(arg, value) returns true if it consumed \p arg;
/// value() returns the next word (std::invalid_argument "<arg> needs a value" at the end).
template <typename Take>
void consumeOptions(int& argc, char** argv, Take&& take) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (!take(a, value)) rest.push_back(argv[i]);
  }
  for (std::size_t i = 0; i < rest.size(); ++i) argv[i] = rest[i];
  argc = static_cast<int>(rest.size());
}

/// Walks a command line option by option, the one loop every tauguard command uses:
///   ArgReader args(argc, argv);
///   while (args.next()) {
///     if (args.is("--robot")) robot = args.value();
///     else if (args.is("--steps")) steps = args.whole();
///     else args.unknown();
///   }
/// Errors are UsageErrors naming the option.
class ArgReader {
 public:
  ArgReader(int argc, char** argv, int first = 1) : argc_(argc), argv_(argv), i_(first - 1) {}
  /// Advances to the next argument; false at the end.
  bool next() {
    if (++i_ >= argc_) return false;
    arg_ = argv_[i_];
    return true;
  }
  const std::string& arg() const { return arg_; }
  bool is(const char* name) const { return arg_ == name; }
  bool isHelp() const { return arg_ == "--help" || arg_ == "-h"; }
  /// The current option's value (the next argument).
  std::string value() {
    if (i_ + 1 >= argc_) throw UsageError(arg_ + " needs a value");
    return argv_[++i_];
  }
  /// The value as a number, at least \p lo.
  double number(double lo = -std::numeric_limits<double>::infinity()) {
    const std::string option = arg_;
    const double v = parseNumberList(value(), option).front();
    if (!(v >= lo)) throw UsageError(option + " must be >= " + std::to_string(lo));
    return v;
  }
  /// The value as a duration in seconds, in (0, \p max_s] (e.g. --stall-bound).
  double seconds(double max_s) {
    const std::string option = arg_;
    const double v = parseNumberList(value(), option).front();
    if (!(v > 0.0 && v <= max_s)) {
      char text[64];
      std::snprintf(text, sizeof text, " must be in (0, %g] s", max_s);
      throw UsageError(option + text);
    }
    return v;
  }
  /// The value as a whole number >= 0.
  long whole() {
    const std::string option = arg_;
    const double v = parseNumberList(value(), option).front();
    if (v < 0 || v != static_cast<double>(static_cast<long>(v)))
      throw UsageError(option + " must be a whole number >= 0");
    return static_cast<long>(v);
  }
  [[noreturn]] void unknown() const {
    throw UsageError(
        (arg_.size() > 1 && arg_[0] == '-' ? "unknown option " : "unexpected argument ") + arg_);
  }

 private:
  int argc_;
  char** argv_;
  int i_;
  std::string arg_;
};

}  // namespace tauguard
