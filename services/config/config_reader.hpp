#pragma once
/// \file
/// The one reader of tauguard's YAML configuration files (controller parameters, bridge config,
/// scenes, collision models): strict, and every error names the file, the line, the field and
/// the reason.
///
/// Rules, the same for every file and every nested mapping:
///  - a key that the loader does not read is an error (ConfigMap::finish(); typos such as
///    `orgin:` or `disable_colisions:` must not be ignored), with the closest known key;
///  - a key given twice in one mapping is an error (ConfigFile::load(): yaml-cpp 0.7 keeps both
///    pairs in the mapping and `node[key]` silently returns the first one);
///  - keys are plain scalars; values have the type and range the loader asks for, and a range
///    error says the bound ("must be > 0, got 0").
///
/// Use:
///   ConfigFile f = ConfigFile::load(path);
///   ConfigMap top = f.root().map();
///   const double d0 = top.requireNumber("d0", positive);
///   ConfigMap r = top.section("reporting");        // absent: an empty mapping
///   ...
///   r.finish();
///   top.finish();
///
/// Field names are paths: `collision.d0`, `volumes[3].origin.xyz`, `waypoints[0].offset[2]`.
/// Lines are 1-based; the line of a map entry is the line of its key, a missing key is reported
/// at the line of the mapping that lacks it. Everything here runs at configuration time
/// (allocates freely); nothing of it belongs in a loop.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <functional>
#include <initializer_list>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace tauguard {

/// A bad configuration file: what() is "<file>:<line>: <field>: <reason>" (":<line>" left out
/// when there is no line, e.g. a file that cannot be opened).
class ConfigError : public std::runtime_error {
 public:
  /// \param line 1-based, 0 = no line
  ConfigError(std::string file, int line, std::string field, std::string reason);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_ = 0;
  std::string field_, reason_;
};

/// A value check: returns "" when \p v is fine, else the reason ("must be > 0").
using NumberCheck = std::function<std::string(double v)>;
std::string positive(double v);     ///< "must be > 0"
std::string nonNegative(double v);  ///< "must be >= 0"
/// Magnitude at most \p bound ("must be at most 1000 in magnitude").
NumberCheck magnitudeAtMost(double bound);

class ConfigMap;
class ConfigList;

/// One YAML value with where it came from (file, field path, line).
class ConfigValue {
 public:
  ConfigValue(YAML::Node node, std::string file, std::string field, int line);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  int line() const { return line_; }
  const YAML::Node& node() const { return node_; }
  bool isNull() const { return !node_ || node_.IsNull(); }
  bool isScalar() const { return node_ && node_.IsScalar(); }
  bool isList() const { return node_ && node_.IsSequence(); }
  bool isMap() const { return node_ && node_.IsMap(); }

  /// \throws ConfigError(file, line, field, reason), always.
  [[noreturn]] void fail(const std::string& reason) const;

  ConfigMap map() const;    ///< \throws ConfigError if not a mapping
  ConfigList list() const;  ///< \throws ConfigError if not a list
  /// A finite number passing \p check.
  double number(const NumberCheck& check = {}) const;
  /// An integer in [lo, hi].
  int integer(int lo, int hi) const;
  bool boolean() const;      ///< true | false
  std::string text() const;  ///< a scalar (string); null is not a string
  /// A string out of \p allowed.
  std::string choice(std::initializer_list<const char*> allowed) const;
  /// A list of exactly 3 finite numbers, each passing \p check.
  Eigen::Vector3d vector3(const NumberCheck& check = {}) const;
  /// A list of finite numbers; \p size >= 0 requires exactly that many.
  std::vector<double> numbers(int size = -1, const NumberCheck& check = {}) const;

 private:
  std::string scalarText() const;
  YAML::Node node_;
  std::string file_, field_;
  int line_ = 0;
};

/// A YAML list: items are named `<field>[i]`, at their own line.
class ConfigList {
 public:
  explicit ConfigList(const ConfigValue& value);
  std::size_t size() const { return value_.node().size(); }
  bool empty() const { return size() == 0; }
  ConfigValue operator[](std::size_t i) const;
  const ConfigValue& value() const { return value_; }

 private:
  ConfigValue value_;
};

/// A YAML mapping read key by key; finish() rejects every key that was not asked for.
class ConfigMap {
 public:
  /// \p value must be a mapping or null (null = an empty mapping: an absent section).
  explicit ConfigMap(const ConfigValue& value);

  const std::string& file() const { return value_.file(); }
  const std::string& field() const { return value_.field(); }
  int line() const { return value_.line(); }
  [[noreturn]] void fail(const std::string& reason) const { value_.fail(reason); }
  /// The path of a key in this mapping, e.g. "collision.d0".
  std::string field(const std::string& key) const;

  /// Whether \p key is present (does not mark it as read).
  bool has(const std::string& key) const;
  /// The value of \p key, marked as read; empty if absent.
  std::optional<ConfigValue> find(const std::string& key);
  /// The value of \p key, marked as read. \throws ConfigError "missing (required)"
  ConfigValue require(const std::string& key);
  /// \throws ConfigError at this mapping's line for the absent \p key, naming a key of the
  /// mapping that looks like a misspelling of it ("'duraton' at line 3 looks like ...").
  [[noreturn]] void failMissing(const std::string& key, const std::string& reason) const;
  /// Marks \p key as known without reading it (a key that another loader of the same file reads).
  void allow(const std::string& key) { seen_.insert(key); }

  /// A nested mapping; absent: an empty one (its finish() then checks nothing).
  ConfigMap section(const std::string& key);
  ConfigMap requireSection(const std::string& key);

  double number(const std::string& key, double fallback, const NumberCheck& check = {});
  double requireNumber(const std::string& key, const NumberCheck& check = {});
  std::optional<double> optionalNumber(const std::string& key, const NumberCheck& check = {});
  int integer(const std::string& key, int fallback, int lo, int hi);
  int requireInteger(const std::string& key, int lo, int hi);
  bool boolean(const std::string& key, bool fallback);
  bool requireBoolean(const std::string& key);
  std::string text(const std::string& key, const std::string& fallback);
  std::string requireText(const std::string& key);
  std::string choice(const std::string& key, const std::string& fallback,
                     std::initializer_list<const char*> allowed);

  /// \throws ConfigError for the first key (in file order) not read: "unknown key", with the
  /// closest known key if one is near ("did you mean 'origin'?") and the list of known keys.
  void finish() const;

 private:
  ConfigValue value_;
  std::set<std::string> seen_;
};

/// A parsed YAML file. Loading rejects syntax errors (with their line), duplicate keys and
/// non-scalar keys in every mapping of the document, and documents nested deeper than 64.
class ConfigFile {
 public:
  /// \throws ConfigError (cannot open, syntax, duplicate key, ...)
  static ConfigFile load(const std::string& path);
  /// Same, from text; \p source_name names it in messages.
  static ConfigFile parse(const std::string& text, const std::string& source_name);

  /// The whole document (field "(top level)", line 1).
  ConfigValue root() const;
  const std::string& file() const { return file_; }

 private:
  ConfigFile(YAML::Node root, std::string file) : root_(std::move(root)), file_(std::move(file)) {}
  YAML::Node root_;
  std::string file_;
};

}  // namespace tauguard
