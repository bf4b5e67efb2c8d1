// The one config reader: unknown keys, duplicate keys, types and ranges are errors naming the
// file, the line, the field and the reason.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/config_error.hpp"
#include "services/config/config_reader.hpp"

namespace {

using tauguard::ConfigError;
using tauguard::ConfigFile;
using tauguard::ConfigList;
using tauguard::ConfigMap;
using tauguard::ConfigValue;

/// Runs \p read and expects a ConfigError at \p line naming \p field, with \p reason in it.
template <typename F>
void expectError(F&& read, int line, const std::string& field, const std::string& reason) {
  const std::string what =
      tauguard::test::expectConfigError(std::forward<F>(read), "t.yaml", line, field, reason);
  if (!what.empty()) {
    EXPECT_EQ(what.rfind("t.yaml:" + std::to_string(line) + ": " + field + ": ", 0), 0u) << what;
  }
}

ConfigMap top(const std::string& text) {
  return ConfigFile::parse(text, "t.yaml").root().map();
}

TEST(ConfigReader, ReadsTypedValues) {
  ConfigMap m =
      top("a: 1.5\n"
          "n: 7\n"
          "flag: true\n"
          "name: hello\n"
          "kind: cubic\n"
          "xyz: [1, 2, 3]\n"
          "sub:\n"
          "  k: 2\n");
  EXPECT_DOUBLE_EQ(m.requireNumber("a", tauguard::positive), 1.5);
  EXPECT_EQ(m.requireInteger("n", 0, 10), 7);
  EXPECT_TRUE(m.requireBoolean("flag"));
  EXPECT_EQ(m.requireText("name"), "hello");
  EXPECT_EQ(m.choice("kind", "affine", {"cubic", "affine"}), "cubic");
  EXPECT_EQ(m.require("xyz").vector3(), Eigen::Vector3d(1, 2, 3));
  ConfigMap sub = m.section("sub");
  EXPECT_EQ(sub.field("k"), "sub.k");
  EXPECT_EQ(sub.requireInteger("k", 0, 5), 2);
  sub.finish();
  // Defaults for absent keys; absent sections are empty.
  EXPECT_DOUBLE_EQ(m.number("absent", 4.0), 4.0);
  EXPECT_EQ(m.text("absent_text", "x"), "x");
  EXPECT_FALSE(m.optionalNumber("absent_opt").has_value());
  ConfigMap none = m.section("no_section");
  EXPECT_DOUBLE_EQ(none.number("x", 3.0), 3.0);
  none.finish();
  EXPECT_NO_THROW(m.finish());
}

TEST(ConfigReader, UnknownKeyIsAnErrorWithItsLineAndTheClosestKnownKey) {
  const std::string text =
      "volumes:\n"
      "  - name: v\n"
      "    orgin: {xyz: [0, 0, 0]}\n";
  ConfigMap m = top(text);
  ConfigList vols = m.require("volumes").list();
  ConfigMap v = vols[0].map();
  v.text("name", "");
  v.section("origin").finish();
  expectError([&] { v.finish(); }, 3, "volumes[0].orgin", "unknown key (did you mean 'origin'?)");
  // Nested mapping: a typo below a known key.
  ConfigMap n = top("reporting:\n  d0: 0.1\n  margn: 0.02\n");
  ConfigMap r = n.section("reporting");
  r.number("d0", 0.1);
  r.number("margin", 0.02);
  expectError([&] { r.finish(); }, 3, "reporting.margn", "did you mean 'margin'?");
  // Far from every known key: no suggestion, but the known keys are listed.
  ConfigMap f = top("zzz: 1\n");
  f.number("d0", 0.1);
  expectError([&] { f.finish(); }, 1, "zzz", "unknown key; known keys: d0");
  // Two edits in a two-letter name is another name, not a typo; a swap of neighbours is one edit.
  ConfigMap g = top("z2: 1\n");
  g.number("d0", 0.1);
  expectError([&] { g.finish(); }, 1, "z2", "unknown key; known keys: d0");
  ConfigMap h = top("o: {xzy: [0, 0, 1]}\n");
  ConfigMap o = h.section("o");
  o.optionalNumber("xyz");
  o.optionalNumber("rpy");
  expectError([&] { o.finish(); }, 1, "o.xzy",
              "unknown key (did you mean 'xyz'?); known keys: rpy, xyz");
}

TEST(ConfigReader, DuplicateKeysAreErrorsAtEveryLevel) {
  // yaml-cpp 0.7 keeps both pairs; node["d0"] would silently return the first.
  expectError([] { ConfigFile::parse("d0: 0.1\nz2: 0.2\nd0: 0.3\n", "t.yaml"); }, 3, "d0",
              "duplicate key (first given at line 1");
  expectError([] { ConfigFile::parse("collision:\n  d0: 0.1\n  d0: 0.3\n", "t.yaml"); }, 3,
              "collision.d0", "duplicate key (first given at line 2");
  expectError([] { ConfigFile::parse("v:\n  - {a: 1, b: 2, a: 3}\n", "t.yaml"); }, 2, "v[0].a",
              "duplicate key");
  // The same key in different mappings is fine.
  EXPECT_NO_THROW(ConfigFile::parse("a: {x: 1}\nb: {x: 2}\n", "t.yaml"));
}

TEST(ConfigReader, RangeAndTypeErrorsSayTheBound) {
  ConfigMap m =
      top("d0: 0\nneg: -1\nbig: 5000\nnan: .nan\nword: ten\ni: 2.5\nj: 99\nb: maybe\nc: hard\nl: "
          "[1, x, 3]\n");
  expectError([&] { m.requireNumber("d0", tauguard::positive); }, 1, "d0", "must be > 0, got 0");
  expectError([&] { m.requireNumber("neg", tauguard::nonNegative); }, 2, "neg",
              "must be >= 0, got -1");
  expectError([&] { m.requireNumber("big", tauguard::magnitudeAtMost(1000)); }, 3, "big",
              "must be at most 1000 in magnitude");
  expectError([&] { m.requireNumber("nan"); }, 4, "nan", "must be finite");
  expectError([&] { m.requireNumber("word"); }, 5, "word", "must be a number, got 'ten'");
  expectError([&] { m.requireInteger("i", 1, 10); }, 6, "i",
              "must be an integer in 1..10, got '2.5'");
  expectError([&] { m.requireInteger("j", 1, 10); }, 7, "j", "must be an integer in 1..10, got 99");
  expectError([&] { m.requireBoolean("b"); }, 8, "b", "must be true or false");
  expectError(
      [&] {
        m.choice("c", "", {"shaped", "classical"});
      },
      9, "c", "must be one of shaped, classical, got 'hard'");
  expectError([&] { m.require("l").vector3(); }, 10, "l[1]", "must be a number, got 'x'");
}

TEST(ConfigReader, ShapesAndMissingKeys) {
  ConfigMap m = top("s: {a: 1}\nl: [1, 2]\nn:\nt: [a]\n");
  // A missing key is reported at the mapping that lacks it.
  ConfigMap s = m.section("s");
  expectError([&] { s.requireNumber("b"); }, 1, "s.b", "missing (required)");
  expectError([&] { m.require("missing"); }, 1, "missing", "missing (required)");
  expectError([&] { m.require("l").vector3(); }, 2, "l",
              "must be a list of 3 numbers, has 2 entries");
  expectError([&] { m.require("l").map(); }, 2, "l", "must be a mapping");
  expectError([&] { m.require("s").list(); }, 1, "s", "must be a list");
  expectError([&] { m.requireNumber("n"); }, 3, "n", "must be a number, got (nothing)");
  expectError([&] { m.requireText("t"); }, 4, "t", "must be a string, got (a list)");
  expectError([&] { m.require("l").numbers(3); }, 2, "l", "has 2 entries");
  EXPECT_EQ(m.require("l").numbers().size(), 2u);
  // A missing key with a near miss in the mapping names it.
  ConfigMap typo = top("w:\n  offset: 1\n  duraton: 2\n");
  ConfigMap w = typo.section("w");
  expectError([&] { w.requireNumber("duration"); }, 1, "w.duration",
              "missing (required); 'duraton' at line 3 looks like a misspelling of it");
}

TEST(ConfigReader, ListItemsHaveTheirOwnLineAndIndex) {
  ConfigMap m = top("w:\n  - {d: 1}\n  - {d: 0}\n");
  const ConfigList w = m.require("w").list();
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[1].line(), 3);
  EXPECT_EQ(w[1].field(), "w[1]");
  ConfigMap second = w[1].map();
  expectError([&] { second.requireNumber("d", tauguard::positive); }, 3, "w[1].d",
              "must be > 0, got 0");
}

TEST(ConfigReader, DocumentLevelErrors) {
  expectError([] { ConfigFile::parse("a: [1, 2\n", "t.yaml"); }, 2, "(syntax)", "malformed YAML");
  expectError([] { ConfigFile::parse("[a]: 1\n", "t.yaml"); }, 1, "(key)",
              "keys must be plain names");
  expectError([] { ConfigFile::parse("a: 1\n---\nb: 2\n", "t.yaml"); }, 2, "(top level)",
              "more than one YAML document");
  expectError([] { top("- 1\n- 2\n"); }, 1, "(top level)", "must be a mapping");
  // Found by fuzz_bridge_config: YAML::LoadAll yields empty documents forever for this input.
  expectError([] { ConfigFile::parse(",NULLtO ", "t.yaml"); }, 1, "(top level)",
              "more than one YAML document");
  std::string deep;
  for (int i = 0; i < 70; ++i) deep += "[";
  for (int i = 0; i < 70; ++i) deep += "]";
  expectError([&] { ConfigFile::parse("a: " + deep + "\n", "t.yaml"); }, 1,
              "a" +
                  [] {
                    std::string f;
                    for (int i = 0; i < 64; ++i) f += "[0]";
                    return f;
                  }(),
              "nested deeper than 64");
  // Aliases that expand to a huge tree are refused, not walked for minutes.
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 8; ++i) {
    std::string name = "a";
    name += std::to_string(i);
    bomb += name;
    bomb += ": &";
    bomb += name;
    bomb += " [";
    for (int k = 0; k < 10; ++k) {
      bomb += k ? ", *a" : "*a";
      bomb += std::to_string(i - 1);
    }
    bomb += "]\n";
  }
  try {
    ConfigFile::parse(bomb, "t.yaml");
    ADD_FAILURE() << "alias bomb accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(e.reason().find("more than 1000000 values"), std::string::npos) << e.what();
  }
  // An empty file is an empty mapping: the loader's required keys then name what is missing.
  ConfigMap empty = top("");
  expectError([&] { empty.require("collision"); }, 1, "collision", "missing (required)");
}

TEST(ConfigReader, FileErrors) {
  try {
    ConfigFile::load("/nonexistent/x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/x.yaml");
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/x.yaml: (file): cannot open", 0), 0u)
        << e.what();
  }
  EXPECT_THROW(ConfigFile::load(::testing::TempDir()), ConfigError);  // a directory
  const std::string path = ::testing::TempDir() + "/config_reader_dup.yaml";
  std::ofstream(path) << "a: 1\nb: 2\nb: 3\n";
  try {
    ConfigFile::load(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.field(), "b");
  }
  std::remove(path.c_str());
}

TEST(ConfigReader, ValueFailNamesItsPlace) {
  ConfigMap m = top("x: 1\ny: 2\n");
  const ConfigValue y = m.require("y");
  expectError([&] { y.fail("must be shorter than x"); }, 2, "y", "must be shorter than x");
}

}  // namespace
