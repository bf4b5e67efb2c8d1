#include "services/config/config_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tauguard {

namespace {

std::string describe(const std::string& file, int line, const std::string& field,
                     const std::string& reason) {
  return file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + field + ": " +
         reason;
}

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// 1-based line of a node, \p fallback when yaml-cpp has no mark for it.
int lineOf(const YAML::Node& n, int fallback) {
  if (!n.IsDefined()) return fallback;
  const int l = n.Mark().line;
  return l >= 0 ? l + 1 : fallback;
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() || path == "(top level)" ? key : path + "." + key;
}

/// Edit distance (insertions, deletions, substitutions and swaps of neighbours each count 1;
/// "optimal string alignment"), for "did you mean" on unknown keys.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

/// Whether \p typed looks like a misspelling of \p known: one edit for names of up to 4
/// characters, two for longer ones, and never all of the name ("d0" is not "z2").
bool nearMiss(const std::string& typed, const std::string& known) {
  const std::size_t n = std::min(typed.size(), known.size());
  const std::size_t d = editDistance(typed, known);
  return d > 0 && d <= (n <= 4 ? 1u : 2u) && d < n;
}

/// Counts documents (and where the last one starts) without building them.
struct DocumentCounter : YAML::EventHandler {
  int last_line = 0;
  void OnDocumentStart(const YAML::Mark& m) override { last_line = m.line >= 0 ? m.line + 1 : 1; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

constexpr int kMaxDepth = 64;
constexpr long kMaxNodes = 1'000'000;  // aliases can make a small file a huge tree

/// Rejects duplicate and non-scalar keys in every mapping below \p n.
void checkKeys(const YAML::Node& n, const std::string& file, const std::string& field, int line,
               int depth, long& budget) {
  if (--budget < 0)
    throw ConfigError(file, line, field, "more than 1000000 values (alias expansion?)");
  if (depth > kMaxDepth) throw ConfigError(file, line, field, "nested deeper than 64 levels");
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      checkKeys(n[i], file, field + "[" + std::to_string(i) + "]", lineOf(n[i], line), depth + 1,
                budget);
  } else if (n.IsMap()) {
    std::vector<std::pair<std::string, int>> keys;
    for (const auto& kv : n) {
      const int kline = lineOf(kv.first, line);
      if (!kv.first.IsScalar())
        throw ConfigError(file, kline, join(field, "(key)"), "keys must be plain names");
      const std::string& k = kv.first.Scalar();
      for (const auto& [seen, seen_line] : keys) {
        if (seen == k)
          throw ConfigError(file, kline, join(field, k),
                            "duplicate key (first given at line " + std::to_string(seen_line) +
                                "; YAML would silently keep that one)");
      }
      keys.emplace_back(k, kline);
      checkKeys(kv.second, file, join(field, k), kline, depth + 1, budget);
    }
  }
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string field, std::string reason)
    : std::runtime_error(describe(file, line, field, reason)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

std::string positive(double v) {
  return v > 0 ? "" : "must be > 0";
}
std::string nonNegative(double v) {
  return v >= 0 ? "" : "must be >= 0";
}
NumberCheck magnitudeAtMost(double bound) {
  return [bound](double v) {
    return std::abs(v) <= bound ? "" : "must be at most " + str(bound) + " in magnitude";
  };
}

// ------------------------------------------------------------------------------ ConfigValue

ConfigValue::ConfigValue(YAML::Node node, std::string file, std::string field, int line)
    : node_(std::move(node)), file_(std::move(file)), field_(std::move(field)), line_(line) {}

void ConfigValue::fail(const std::string& reason) const {
  throw ConfigError(file_, line_, field_, reason);
}

std::string ConfigValue::scalarText() const {
  if (isNull()) return "(nothing)";
  if (isList()) return "(a list)";
  if (isMap()) return "(a mapping)";
  return "'" + node_.Scalar() + "'";
}

ConfigMap ConfigValue::map() const {
  return ConfigMap(*this);
}
ConfigList ConfigValue::list() const {
  return ConfigList(*this);
}

double ConfigValue::number(const NumberCheck& check) const {
  double v = 0.0;
  if (!isScalar()) fail("must be a number, got " + scalarText());
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
    fail("must be a number, got " + scalarText());
  }
  if (!std::isfinite(v)) fail("must be finite, got " + scalarText());
  if (check) {
    const std::string why = check(v);
    if (!why.empty()) fail(why + ", got " + node_.Scalar());
  }
  return v;
}

int ConfigValue::integer(int lo, int hi) const {
  const std::string range = "an integer in " + std::to_string(lo) + ".." + std::to_string(hi);
  if (!isScalar()) fail("must be " + range + ", got " + scalarText());
  int v = 0;
  try {
    v = node_.as<int>();
  } catch (const YAML::Exception&) {
    fail("must be " + range + ", got " + scalarText());
  }
  if (v < lo || v > hi) fail("must be " + range + ", got " + std::to_string(v));
  return v;
}

bool ConfigValue::boolean() const {
  if (!isScalar()) fail("must be true or false, got " + scalarText());
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("must be true or false, got " + scalarText());
  }
}

std::string ConfigValue::text() const {
  if (!isScalar()) fail("must be a string, got " + scalarText());
  return node_.Scalar();
}

std::string ConfigValue::choice(std::initializer_list<const char*> allowed) const {
  const std::string v = text();
  std::string list;
  for (const char* a : allowed) {
    if (v == a) return v;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  fail("must be one of " + list + ", got '" + v + "'");
}

std::vector<double> ConfigValue::numbers(int size, const NumberCheck& check) const {
  const std::string shape =
      size >= 0 ? "a list of " + std::to_string(size) + " numbers" : "a list of numbers";
  if (!isList()) fail("must be " + shape + ", got " + scalarText());
  const ConfigList l(*this);
  if (size >= 0 && static_cast<int>(l.size()) != size)
    fail("must be " + shape + ", has " + std::to_string(l.size()) + " entries");
  std::vector<double> out;
  for (std::size_t i = 0; i < l.size(); ++i) out.push_back(l[i].number(check));
  return out;
}

Eigen::Vector3d ConfigValue::vector3(const NumberCheck& check) const {
  const std::vector<double> v = numbers(3, check);
  return {v[0], v[1], v[2]};
}

// ------------------------------------------------------------------------------ ConfigList

ConfigList::ConfigList(const ConfigValue& value) : value_(value) {
  if (!value.isList()) value.fail("must be a list");
}

ConfigValue ConfigList::operator[](std::size_t i) const {
  const YAML::Node item = value_.node()[i];
  return ConfigValue(item, value_.file(), value_.field() + "[" + std::to_string(i) + "]",
                     item.IsNull() ? value_.line() : lineOf(item, value_.line()));
}

// ------------------------------------------------------------------------------ ConfigMap

ConfigMap::ConfigMap(const ConfigValue& value) : value_(value) {
  if (!value.isNull() && !value.isMap()) value.fail("must be a mapping");
}

std::string ConfigMap::field(const std::string& key) const {
  return join(value_.field(), key);
}

bool ConfigMap::has(const std::string& key) const {
  if (!value_.isMap()) return false;
  for (const auto& kv : value_.node())
    if (kv.first.IsScalar() && kv.first.Scalar() == key) return true;
  return false;
}

std::optional<ConfigValue> ConfigMap::find(const std::string& key) {
  seen_.insert(key);
  if (!value_.isMap()) return std::nullopt;
  for (const auto& kv : value_.node()) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key)
      return ConfigValue(kv.second, value_.file(), field(key), lineOf(kv.first, value_.line()));
  }
  return std::nullopt;
}

ConfigValue ConfigMap::require(const std::string& key) {
  std::optional<ConfigValue> v = find(key);
  if (!v) failMissing(key, "missing (required)");
  return *v;
}

void ConfigMap::failMissing(const std::string& key, const std::string& reason) const {
  std::string why = reason;
  if (value_.isMap()) {  // a misspelling of it is the likely cause: name it
    for (const auto& kv : value_.node()) {
      const std::string& k = kv.first.Scalar();
      if (!seen_.count(k) && nearMiss(k, key)) {
        why += "; '" + k + "' at line " + std::to_string(lineOf(kv.first, value_.line())) +
               " looks like a misspelling of it";
        break;
      }
    }
  }
  throw ConfigError(value_.file(), value_.line(), field(key), why);
}

ConfigMap ConfigMap::section(const std::string& key) {
  if (std::optional<ConfigValue> v = find(key)) return v->map();
  return ConfigMap(ConfigValue(YAML::Node(), value_.file(), field(key), value_.line()));
}

ConfigMap ConfigMap::requireSection(const std::string& key) {
  return require(key).map();
}

double ConfigMap::number(const std::string& key, double fallback, const NumberCheck& check) {
  return optionalNumber(key, check).value_or(fallback);
}
double ConfigMap::requireNumber(const std::string& key, const NumberCheck& check) {
  return require(key).number(check);
}
std::optional<double> ConfigMap::optionalNumber(const std::string& key, const NumberCheck& check) {
  if (std::optional<ConfigValue> v = find(key)) return v->number(check);
  return std::nullopt;
}
int ConfigMap::integer(const std::string& key, int fallback, int lo, int hi) {
  if (std::optional<ConfigValue> v = find(key)) return v->integer(lo, hi);
  return fallback;
}
int ConfigMap::requireInteger(const std::string& key, int lo, int hi) {
  return require(key).integer(lo, hi);
}
bool ConfigMap::boolean(const std::string& key, bool fallback) {
  if (std::optional<ConfigValue> v = find(key)) return v->boolean();
  return fallback;
}
bool ConfigMap::requireBoolean(const std::string& key) {
  return require(key).boolean();
}
std::string ConfigMap::text(const std::string& key, const std::string& fallback) {
  if (std::optional<ConfigValue> v = find(key)) return v->text();
  return fallback;
}
std::string ConfigMap::requireText(const std::string& key) {
  return require(key).text();
}
std::string ConfigMap::choice(const std::string& key, const std::string& fallback,
                              std::initializer_list<const char*> allowed) {
  if (std::optional<ConfigValue> v = find(key)) return v->choice(allowed);
  return fallback;
}

void ConfigMap::finish() const {
  if (!value_.isMap()) return;
  for (const auto& kv : value_.node()) {
    const std::string& k = kv.first.Scalar();  // keys are scalars (checked at load)
    if (seen_.count(k)) continue;
    std::string reason = "unknown key";
    std::string closest;
    std::size_t best = 0;
    std::string known;
    for (const std::string& s : seen_) {
      known += (known.empty() ? "" : ", ") + s;
      const std::size_t d = editDistance(k, s);
      if (nearMiss(k, s) && (closest.empty() || d < best)) best = d, closest = s;
    }
    if (!closest.empty()) reason += " (did you mean '" + closest + "'?)";
    reason += known.empty() ? "; this mapping takes no keys" : "; known keys: " + known;
    throw ConfigError(value_.file(), lineOf(kv.first, value_.line()), field(k), reason);
  }
}

// ------------------------------------------------------------------------------ ConfigFile

ConfigFile ConfigFile::parse(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  int second_document_line = 0;
  try {
    root = YAML::Load(text);  // the first document
    // A second document would be ignored by Load. Not YAML::LoadAll: on some inputs (",x")
    // yaml-cpp 0.7's parser yields empty documents forever, so at most two are asked for.
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentCounter counter;
    if (parser.HandleNextDocument(counter) && parser.HandleNextDocument(counter))
      second_document_line = counter.last_line;
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "(syntax)",
                      "malformed YAML: " + e.msg);
  }
  if (second_document_line > 0)
    throw ConfigError(
        source_name, second_document_line, "(top level)",
        "more than one YAML document ('---'; or a stray token yaml-cpp reads as one): a "
        "configuration file holds one");
  long budget = kMaxNodes;
  checkKeys(root, source_name, "(top level)", 1, 0, budget);
  return ConfigFile(root, source_name);
}

ConfigFile ConfigFile::load(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path, 0, "(file)", "is a directory, not a YAML file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ConfigError(path, 0, "(file)", std::string("cannot open: ") + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(path, 0, "(file)", "cannot read");
  return parse(ss.str(), path);
}

ConfigValue ConfigFile::root() const {
  return ConfigValue(root_, file_, "(top level)", 1);
}

}  // namespace tauguard
