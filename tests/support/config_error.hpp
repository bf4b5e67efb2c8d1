#pragma once
/// \file
/// The one check of a ConfigError for the config tests: the file, the line, the field and the
/// reason a loader names for a bad input.

#include <gtest/gtest.h>

#include <string>

#include "services/config/config_reader.hpp"

namespace tauguard::test {

/// Runs \p load and expects a ConfigError in \p file at \p line naming \p field, with \p reason
/// in its reason. Returns the error's what() ("" when \p load threw nothing).
template <typename F>
std::string expectConfigError(F&& load, const std::string& file, int line, const std::string& field,
                              const std::string& reason) {
  try {
    load();
    ADD_FAILURE() << "no error; expected " << file << ":" << line << ": " << field << ": "
                  << reason;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    return e.what();
  }
  return "";
}

}  // namespace tauguard::test
