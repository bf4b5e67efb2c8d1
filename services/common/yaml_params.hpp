#pragma once
/// \file
/// Validated parameters from YAML: every error names the file, the field and the reason.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>

namespace tauguard {

/// A bad configuration value: what() is "<file>: <field>: <reason>".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string field, std::string reason)
      : std::runtime_error(file + ": " + field + ": " + reason), file_(std::move(file)), field_(std::move(field)), reason_(std::move(reason)) {}
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, field_, reason_;
};

/// Reads one YAML mapping with typed, validated accessors. Unknown keys are reported by
/// finish(): they are usually typos.
class YamlSection {
 public:
  YamlSection(YAML::Node node, std::string file, std::string path) : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
    if (node_ && !node_.IsMap()) throw ConfigError(file_, path_.empty() ? "(top level)" : path_, "must be a mapping");
  }

  /// Loads a YAML file's top-level mapping. \throws ConfigError (missing file, syntax error with line).
  static YamlSection loadFile(const std::string& path) {
    try {
      return YamlSection(YAML::LoadFile(path), path, "");
    } catch (const ConfigError&) {
      throw;
    } catch (const YAML::BadFile&) {
      throw ConfigError(path, "(file)", "cannot open file");
    } catch (const YAML::ParserException& e) {
      throw ConfigError(path, "line " + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
    }
  }

  bool has(const std::string& key) const { return node_ && node_[key]; }
  YamlSection section(const std::string& key) {
    seen_.insert(key);
    return YamlSection(node_ ? node_[key] : YAML::Node(), file_, field(key));
  }
  /// The raw node of a key (marked as read), for lists and other shapes. Null if absent.
  YAML::Node raw(const std::string& key) {
    seen_.insert(key);
    return node_ ? node_[key] : YAML::Node();
  }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  /// A number; \p valid returns an empty string when the value is fine, else the reason.
  double number(const std::string& key, double fallback, const std::function<std::string(double)>& valid = {}, bool required = false) {
    seen_.insert(key);
    if (!has(key)) {
      if (required) throw ConfigError(file_, field(key), "missing (required)");
      return fallback;
    }
    double v = 0;
    try {
      v = node_[key].as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file_, field(key), "must be a number, got '" + scalarText(key) + "'");
    }
    if (!std::isfinite(v)) throw ConfigError(file_, field(key), "must be finite");
    if (valid) {
      const std::string why = valid(v);
      if (!why.empty()) throw ConfigError(file_, field(key), why + ", got " + scalarText(key));
    }
    return v;
  }
  int integer(const std::string& key, int fallback, int lo, int hi, bool required = false) {
    seen_.insert(key);
    if (!has(key)) {
      if (required) throw ConfigError(file_, field(key), "missing (required)");
      return fallback;
    }
    int v = 0;
    try {
      v = node_[key].as<int>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file_, field(key), "must be an integer, got '" + scalarText(key) + "'");
    }
    if (v < lo || v > hi) throw ConfigError(file_, field(key), "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(v));
    return v;
  }
  bool boolean(const std::string& key, bool fallback) {
    seen_.insert(key);
    if (!has(key)) return fallback;
    try {
      return node_[key].as<bool>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file_, field(key), "must be true or false, got '" + scalarText(key) + "'");
    }
  }
  std::string text(const std::string& key, const std::string& fallback, const std::set<std::string>& allowed = {}) {
    seen_.insert(key);
    if (!has(key)) return fallback;
    std::string v;
    try {
      v = node_[key].as<std::string>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file_, field(key), "must be a string");
    }
    if (!allowed.empty() && !allowed.count(v)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(file_, field(key), "must be one of " + list + ", got '" + v + "'");
    }
    return v;
  }
  /// Throws for any key not read.
  void finish() const {
    if (!node_) return;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) throw ConfigError(file_, field("(key)"), "keys must be plain names (line " + std::to_string(kv.first.Mark().line + 1) + ")");
      const std::string& k = kv.first.Scalar();
      if (!seen_.count(k)) throw ConfigError(file_, field(k), "unknown key");
    }
  }
  const std::string& file() const { return file_; }

 private:
  std::string scalarText(const std::string& key) const {
    try {
      return node_[key].as<std::string>();
    } catch (...) {
      return "(not a scalar)";
    }
  }
  YAML::Node node_;
  std::string file_, path_;
  std::set<std::string> seen_;
};

inline std::string positive(double v) { return v > 0 ? "" : "must be > 0"; }
inline std::string nonNegative(double v) { return v >= 0 ? "" : "must be >= 0"; }

}  // namespace tauguard
