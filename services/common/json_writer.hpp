#pragma once
/// \file
/// A small streaming JSON writer for the CLI's --json output (a stable interface: see the
/// README). Numbers are written with 17 significant digits so values round-trip exactly.

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

namespace tauguard {

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out) : out_(out) {}

  JsonWriter& beginObject() { return open('{'); }
  JsonWriter& endObject() { return close('}'); }
  JsonWriter& beginArray() { return open('['); }
  JsonWriter& endArray() { return close(']'); }
  JsonWriter& key(const std::string& k) {
    separate();
    string(k);
    out_ << ':';
    after_key_ = true;
    return *this;
  }
  JsonWriter& value(double x) {
    separate();
    if (!std::isfinite(x)) {
      out_ << "null";  // JSON has no inf/nan
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", x);
      out_ << buf;
    }
    return *this;
  }
  JsonWriter& value(int x) {
    separate();
    out_ << x;
    return *this;
  }
  JsonWriter& value(long x) {
    separate();
    out_ << x;
    return *this;
  }
  JsonWriter& value(std::size_t x) {
    separate();
    out_ << x;
    return *this;
  }
  JsonWriter& value(bool x) {
    separate();
    out_ << (x ? "true" : "false");
    return *this;
  }
  JsonWriter& value(const std::string& s) {
    separate();
    string(s);
    return *this;
  }
  JsonWriter& value(const char* s) { return value(std::string(s)); }
  JsonWriter& null() {
    separate();
    out_ << "null";
    return *this;
  }
  template <typename Derived>
  JsonWriter& vector(const Eigen::MatrixBase<Derived>& v) {
    beginArray();
    for (Eigen::Index i = 0; i < v.size(); ++i) value(static_cast<double>(v(i)));
    return endArray();
  }
  /// A matrix as a list of rows.
  template <typename Derived>
  JsonWriter& matrix(const Eigen::MatrixBase<Derived>& m) {
    beginArray();
    for (Eigen::Index r = 0; r < m.rows(); ++r) vector(m.row(r));
    return endArray();
  }
  JsonWriter& strings(const std::vector<std::string>& v) {
    beginArray();
    for (const auto& s : v) value(s);
    return endArray();
  }

 private:
  JsonWriter& open(char c) {
    separate();
    out_ << c;
    first_.push_back(true);
    return *this;
  }
  JsonWriter& close(char c) {
    out_ << c;
    first_.pop_back();
    return *this;
  }
  void separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_.empty()) {
      if (!first_.back()) out_ << ',';
      first_.back() = false;
    }
  }
  void string(const std::string& s) {
    out_ << '"';
    for (char ch : s) {
      switch (ch) {
        case '"':
          out_ << "\\\"";
          break;
        case '\\':
          out_ << "\\\\";
          break;
        case '\n':
          out_ << "\\n";
          break;
        case '\t':
          out_ << "\\t";
          break;
        case '\r':
          out_ << "\\r";
          break;
        default:
          if (static_cast<unsigned char>(ch) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", ch);
            out_ << buf;
          } else {
            out_ << ch;
          }
      }
    }
    out_ << '"';
  }

  std::ostream& out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

}  // namespace tauguard
