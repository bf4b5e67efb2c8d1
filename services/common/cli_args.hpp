#pragma once
/// \file
/// Command-line helpers shared by the tauguard subcommands.

#include <stdexcept>
#include <string>
#include <vector>

namespace tauguard {

/// A usage error: printed with the subcommand's usage line, exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses "a,b,c" into numbers; \p what names the option in messages.
inline std::vector<double> parseNumberList(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find(',', start);
    const std::string item = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size()) throw UsageError(what + ": '" + item + "' is not a number");
    values.push_back(v);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return values;
}

}  // namespace tauguard
