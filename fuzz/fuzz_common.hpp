#pragma once
/// \file
/// Shared helpers of the libFuzzer targets (fuzz/*.cpp): what counts as a bug, a private
/// scratch directory in /dev/shm for loaders that only take a path, finiteness checks.
///
/// Contract of every target: the loader's documented exceptions are fine (bad input is
/// refused with a message); anything else is a bug and aborts, so that libFuzzer records the
/// input as a crash: a crash or sanitizer report, an exception of another type, or a value
/// that must be finite but is not.

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <set>
#include <fstream>
#include <string>
#include <typeinfo>

#include <cxxabi.h>

namespace tauguard::fuzz {

/// Thrown by bug() in discovery mode (see bug()); not a std::exception.
struct Continue {};

/// Reports a bug and aborts (libFuzzer saves the input as crash-<sha1>).
/// Discovery mode, TAUGUARD_FUZZ_CONTINUE=1 (never in CI): each distinct message is printed once
/// with the input saved as <TAUGUARD_FUZZ_CONTINUE_DIR or .>/bug-<n>, and fuzzing goes on, so one
/// run shows every kind of bug instead of the first. Sanitizer reports still stop the run.
[[noreturn]] void bug(const std::string& what);

/// The current input (set by entry(), for discovery mode).
inline const std::uint8_t*& currentData() {
  static const std::uint8_t* d = nullptr;
  return d;
}
inline std::size_t& currentSize() {
  static std::size_t n = 0;
  return n;
}

[[noreturn]] inline void bug(const std::string& what) {
  static const bool keep_going = [] {
    const char* e = std::getenv("TAUGUARD_FUZZ_CONTINUE");
    return e && *e && *e != '0';
  }();
  if (!keep_going) {
    std::fprintf(stderr, "\n==tauguard-fuzz== BUG: %s\n", what.c_str());
    std::fflush(stderr);
    std::abort();
  }
  static std::set<std::string> seen;
  // Messages that differ only in numbers are the same bug.
  std::string key;
  for (char c : what)
    if (!(c >= '0' && c <= '9') || key.empty() || key.back() != '#')
      key += (c >= '0' && c <= '9') ? '#' : c;
  if (seen.insert(key).second) {
    const char* dir = std::getenv("TAUGUARD_FUZZ_CONTINUE_DIR");
    const std::string path =
        std::string(dir && *dir ? dir : ".") + "/bug-" + std::to_string(seen.size());
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(currentData()),
               static_cast<std::streamsize>(currentSize()));
    std::fprintf(stderr, "\n==tauguard-fuzz== BUG (continuing): %s  [input: %s]\n", what.c_str(),
                 path.c_str());
    std::fflush(stderr);
  }
  throw Continue{};
}

/// The body of LLVMFuzzerTestOneInput: runs \p f on the input (discovery mode: a bug ends this
/// input only).
template <typename F>
int entry(const std::uint8_t* data, std::size_t size, F&& f) {
  currentData() = data;
  currentSize() = size;
  try {
    f();
  } catch (const Continue&) {
  }
  return 0;
}

inline void require(bool ok, const std::string& what) {
  if (!ok) bug(what);
}

inline void requireFinite(double v, const std::string& what) {
  if (!std::isfinite(v)) bug(what + " is not finite (" + std::to_string(v) + ")");
}

template <typename Derived>
void requireAllFinite(const Derived& m, const std::string& what) {
  if (!m.allFinite()) bug(what + " has non-finite entries");
}

/// The dynamic type name of the exception being handled (inside a catch block).
inline std::string currentExceptionType() {
  const std::type_info* t = abi::__cxa_current_exception_type();
  if (!t) return "(unknown)";
  int status = 0;
  char* name = abi::__cxa_demangle(t->name(), nullptr, nullptr, &status);
  std::string s = status == 0 && name ? name : t->name();
  std::free(name);
  return s;
}

/// Runs \p f; the exception types \p Allowed... are the documented refusals (returns false),
/// any other exception is a bug. Returns true when \p f returned normally.
template <typename... Allowed, typename F>
bool runExpecting(F&& f, const char* api) {
  try {
    f();
    return true;
  } catch (const Continue&) {
    throw;
  } catch (const std::exception& e) {
    // Allowed types are tested by rethrowing: a catch clause per type, in order.
    bool allowed = false;
    ((allowed = allowed ||
                [] {
                  try {
                    throw;
                  } catch (const Allowed&) {
                    return true;
                  } catch (...) {
                    return false;
                  }
                }()),
     ...);
    if (allowed) return false;
    bug(std::string(api) + " threw an undocumented exception " + currentExceptionType() + ": " +
        e.what());
  } catch (...) {
    bug(std::string(api) + " threw a non-std exception " + currentExceptionType());
  }
}

/// A private directory under $TAUGUARD_FUZZ_TMPDIR (default /dev/shm, a RAM disk), removed at
/// exit, for loaders whose API takes a path.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    const char* base = std::getenv("TAUGUARD_FUZZ_TMPDIR");
    std::string tmpl =
        std::string(base && *base ? base : "/dev/shm") + "/tauguard-fuzz-" + tag + "-XXXXXX";
    if (!mkdtemp(tmpl.data())) {
      std::perror(("mkdtemp " + tmpl).c_str());
      std::abort();
    }
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

  /// Writes \p size bytes to \p name in the directory; returns the full path.
  std::string write(const std::string& name, const void* data, std::size_t size) const {
    const std::string p = file(name);
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) {
      std::perror(("write " + p).c_str());
      std::abort();
    }
    return p;
  }

 private:
  std::string path_;
};

/// Reads consecutive values out of the fuzzer's bytes (zeros once exhausted).
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  template <typename T>
  T get() {
    T v{};
    const std::size_t n = remaining() < sizeof(T) ? remaining() : sizeof(T);
    std::memcpy(&v, p_, n);
    p_ += n;
    return v;
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

}  // namespace tauguard::fuzz
