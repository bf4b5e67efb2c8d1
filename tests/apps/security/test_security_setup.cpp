// Security on by default (issue 13 §4, apps/launch/security_setup.hpp): the commands that run
// the system resolve their credentials to --security DIR, TAUGUARD_SECURITY_DIR or a private
// folder generated on first use (mode 0700, the CA keys apart, identities 0600), and --insecure
// is a warning. No DDS traffic: the folder and the files are checked.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "apps/launch/security_setup.hpp"

namespace tauguard::launch {
namespace {

namespace fs = std::filesystem;

unsigned mode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777u;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class SecuritySetup : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("tauguard-security-setup-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    ::unsetenv("TAUGUARD_SECURITY_DIR");
    ::unsetenv("XDG_DATA_HOME");
    ::setenv("TAUGUARD_SECURITY_HOME", (root_ / "home" / "security").c_str(), 1);
  }
  void TearDown() override {
    ::unsetenv("TAUGUARD_SECURITY_HOME");
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  fs::path root_;
};

TEST_F(SecuritySetup, CredentialsAreGeneratedOnFirstUseIntoAPrivateFolder) {
  std::ostringstream first;
  const std::string dir = resolveSecurity({}, "tauguard demo", first);
  EXPECT_EQ(dir, (root_ / "home" / "security").string());
  EXPECT_NE(first.str().find("generating credentials into " + dir), std::string::npos)
      << first.str();
  EXPECT_EQ(mode(dir), 0700u) << "the credentials folder must be private";
  // The CA keys apart, in private/ (the identities' folders hold no CA key).
  const fs::path priv = fs::path(dir) / "private";
  ASSERT_TRUE(fs::is_directory(priv));
  int ca_keys = 0;
  for (const auto& e : fs::directory_iterator(priv))
    ca_keys += read(e.path()).find("PRIVATE KEY") != std::string::npos;
  EXPECT_EQ(ca_keys, 2) << "the identity CA's and the permissions CA's keys";
  for (const char* id : {"sim_bridge", "collision_server", "controller", "monitor"}) {
    const fs::path idir = fs::path(dir) / id;
    ASSERT_TRUE(fs::is_regular_file(idir / "key.pem")) << idir;
    EXPECT_EQ(mode(idir / "key.pem") & 0077u, 0u) << idir / "key.pem"
                                                  << " readable by others";
    for (const auto& e : fs::directory_iterator(idir))
      EXPECT_EQ(e.path().filename().string().find("_ca"), std::string::npos) << e.path();
  }
  // The second use keeps them: same CA, nothing generated.
  const std::string ca = read(fs::path(dir) / "identity_ca.pem");
  std::ostringstream second;
  EXPECT_EQ(resolveSecurity({}, "tauguard demo", second), dir);
  EXPECT_EQ(second.str(), "");
  EXPECT_EQ(read(fs::path(dir) / "identity_ca.pem"), ca);
  // A folder that lost its mode gets it back.
  ::chmod(dir.c_str(), 0755);
  resolveSecurity({}, "tauguard demo", second);
  EXPECT_EQ(mode(dir), 0700u);
}

TEST_F(SecuritySetup, DocumentsMadeFromOtherTemplatesAreIssuedAgainWithTheSameCas) {
  // A folder made by an older tauguard (its permissions lack a topic a process now reads:
  // Fast DDS refuses the reader) is signed again from config/security, with its own CAs.
  std::ostringstream first;
  const std::string dir = resolveSecurity({}, "tauguard demo", first);
  const fs::path stamp = fs::path(dir) / "templates.fnv1a";
  ASSERT_TRUE(fs::is_regular_file(stamp)) << "the templates' fingerprint is kept with them";
  const std::string ca = read(fs::path(dir) / "identity_ca.pem");
  const fs::path perm = fs::path(dir) / "collision_server" / "permissions.p7s";
  std::ofstream(perm) << "signed from older templates\n";
  std::ofstream(stamp) << "0000000000000000\n";
  std::ostringstream again;
  EXPECT_EQ(resolveSecurity({}, "tauguard demo", again), dir);
  EXPECT_NE(again.str().find("changed since " + dir), std::string::npos) << again.str();
  EXPECT_EQ(read(fs::path(dir) / "identity_ca.pem"), ca) << "the same CAs";
  EXPECT_NE(read(perm).find("allow_rule"), std::string::npos) << "signed again";
  // Up to date now: the next use leaves it.
  std::ostringstream third;
  resolveSecurity({}, "tauguard demo", third);
  EXPECT_EQ(third.str(), "");
}

TEST_F(SecuritySetup, TwoCommandsStartedAtOnceGenerateOnce) {
  // Two commands (or two tests) resolving the default folder at the same time: one generates,
  // the other waits for it and uses the result.
  std::ostringstream a, b;
  std::string dir_a, dir_b;
  std::thread other([&] { dir_b = resolveSecurity({}, "tauguard soak", b); });
  dir_a = resolveSecurity({}, "tauguard demo", a);
  other.join();
  EXPECT_EQ(dir_a, dir_b);
  const int generated = (a.str().find("generating credentials") != std::string::npos) +
                        (b.str().find("generating credentials") != std::string::npos);
  EXPECT_EQ(generated, 1) << "first: " << a.str() << "second: " << b.str();
  std::ostringstream third;
  resolveSecurity({}, "tauguard demo", third);
  EXPECT_EQ(third.str(), "") << "complete and up to date after both";
}

TEST_F(SecuritySetup, InsecureIsAWarningAndContradictsAFolder) {
  std::ostringstream out;
  SecurityChoice c;
  c.insecure = true;
  EXPECT_EQ(resolveSecurity(c, "tauguard soak", out), "");
  EXPECT_NE(out.str().find("WARNING: tauguard soak --insecure: DDS Security is off"),
            std::string::npos)
      << out.str();
  EXPECT_FALSE(fs::exists(root_ / "home")) << "--insecure must not generate credentials";
  c.dir = root_.string();
  EXPECT_THROW(resolveSecurity(c, "tauguard soak", out), std::runtime_error);
}

TEST_F(SecuritySetup, AGivenFolderIsCheckedNeverGenerated) {
  std::ostringstream out;
  SecurityChoice c;
  c.dir = (root_ / "given").string();
  fs::create_directories(c.dir);
  try {
    resolveSecurity(c, "tauguard demo", out);
    ADD_FAILURE() << "an empty --security folder was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no identity 'sim_bridge'"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::path(c.dir) / "private")) << "a given folder is never generated";
  ::setenv("TAUGUARD_SECURITY_DIR", c.dir.c_str(), 1);
  EXPECT_THROW(resolveSecurity({}, "tauguard demo", out), std::exception);
  ::unsetenv("TAUGUARD_SECURITY_DIR");
}

TEST_F(SecuritySetup, TheDefaultFolderFollowsTheEnvironment) {
  EXPECT_EQ(defaultSecurityDir(), (root_ / "home" / "security").string());
  ::unsetenv("TAUGUARD_SECURITY_HOME");
  ::setenv("XDG_DATA_HOME", (root_ / "xdg").c_str(), 1);
  EXPECT_EQ(defaultSecurityDir(), (root_ / "xdg" / "tauguard" / "security").string());
  ::unsetenv("XDG_DATA_HOME");
  const char* home = std::getenv("HOME");
  if (home) {
    EXPECT_EQ(defaultSecurityDir(), std::string(home) + "/.local/share/tauguard/security");
  }
}

}  // namespace
}  // namespace tauguard::launch
