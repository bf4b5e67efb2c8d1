#include "security_setup.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "services/common/paths.hpp"
#include "services/dds/participant.hpp"
#include "services/node/identity.hpp"

namespace tauguard::launch {

namespace fs = std::filesystem;

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

/// Every identity the system's processes and this command's recorder use.
constexpr const char* kIdentities[] = {"sim_bridge",     "collision_server", "controller",
                                       "monitor",        "pingpong_ping",    "pingpong_pong",
                                       "obstacle_source"};

bool haveCredentials(const std::string& dir) {
  try {
    for (const char* id : kIdentities) dds::securityFiles(dir, id);
    return true;
  } catch (const dds::DdsError&) {
    return false;
  }
}

/// What the folder's signed documents were made from: FNV-1a 64 of config/security's
/// governance and permission templates (names and contents, in name order), in hex.
std::string templatesFingerprint() {
  const fs::path root = fs::path(configDir()) / "security";
  std::vector<fs::path> files = {root / "governance.xml"};
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root / "permissions", ec))
    if (e.path().extension() == ".xml") files.push_back(e.path());
  std::sort(files.begin() + 1, files.end());
  std::uint64_t h = node::kFnvOffset;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    h = node::fnv1a(f.filename().string(), h);
    h = node::fnv1a(text.str(), h);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::string readFingerprint(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "templates.fnv1a");
  std::string line;
  std::getline(in, line);
  return line;
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

const char* securityOptionsHelp() {
  return "  --security DIR           DDS Security credentials (scripts/make_security.sh DIR); "
         "default: TAUGUARD_SECURITY_DIR,\n"
         "                           else a private folder generated on first use "
         "(TAUGUARD_SECURITY_HOME,\n"
         "                           else $XDG_DATA_HOME or ~/.local/share, /tauguard/security)\n"
         "  --insecure               DDS Security off (a warning): anyone on the network may "
         "then command the robot\n";
}

std::string defaultSecurityDir() {
  if (const char* h = env("TAUGUARD_SECURITY_HOME")) return fs::absolute(h).string();
  if (const char* x = env("XDG_DATA_HOME"))
    return (fs::absolute(x) / "tauguard" / "security").string();
  const char* home = env("HOME");
  if (!home)
    throw std::runtime_error(
        "DDS Security: no HOME for the default credentials folder: give --security DIR or "
        "TAUGUARD_SECURITY_HOME");
  return (fs::path(home) / ".local" / "share" / "tauguard" / "security").string();
}

namespace {

/// An exclusive flock on \p path (created), held for its lifetime: two commands started at once
/// (or two tests) must not both generate into one folder.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& path) {
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0)
      throw std::runtime_error("DDS Security: cannot lock " + path.string());
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

void ensureCredentials(const std::string& dir, std::ostream& out) {
  const fs::path folder = fs::path(dir).lexically_normal();
  std::string lock_name = folder.filename().string();
  lock_name.insert(lock_name.begin(), '.');
  lock_name += ".lock";
  const FolderLock lock(folder.parent_path() / lock_name);
  const std::string fingerprint = templatesFingerprint();
  const bool have = haveCredentials(dir);
  if (have && readFingerprint(dir) == fingerprint) {
    ::chmod(dir.c_str(), 0700);
    return;
  }
  const fs::path script = fs::path(configDir()).parent_path() / "scripts" / "make_security.sh";
  if (!fs::is_regular_file(script))
    throw std::runtime_error("DDS Security: " + dir + " has no credentials and " + script.string() +
                             " is missing to generate them: give --security DIR (credentials of "
                             "scripts/make_security.sh) or --insecure");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || ::chmod(dir.c_str(), 0700) != 0)
    throw std::runtime_error("DDS Security: cannot create " + dir + " with mode 0700" +
                             (ec ? ": " + ec.message() : std::string()));
  if (have)  // made from other templates (an older tauguard): Fast DDS would refuse a topic
    out << "DDS Security: the permission templates in " << configDir() << "/security changed since "
        << dir
        << " was made: issuing the governance, permissions and identities again with its CAs\n";
  else
    out << "DDS Security: generating credentials into " << dir
        << " (mode 0700; the CA keys apart in " << (fs::path(dir) / "private").string()
        << ": keep them off the robot)\n";
  const std::string log = dir + "/make_security.log";
  const std::string cmd =
      quoted(script.string()) + " " + quoted(dir) + " >" + quoted(log) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  fs::remove(log, ec);
  if (rc != 0 || !haveCredentials(dir))
    throw std::runtime_error("DDS Security: " + script.string() + " " + dir + " failed (status " +
                             std::to_string(rc) + "):\n" + text.str());
  std::ofstream(fs::path(dir) / "templates.fnv1a") << fingerprint << "\n";
  ::chmod(dir.c_str(), 0700);
}

std::string resolveSecurity(const SecurityChoice& choice, const std::string& command,
                            std::ostream& out) {
  if (choice.insecure) {
    if (!choice.dir.empty())
      throw std::runtime_error(command + ": --insecure and --security " + choice.dir +
                               " contradict each other");
    out << "WARNING: " << command
        << " --insecure: DDS Security is off: any participant on the network can read the "
           "robot's state and command its torques\n";
    return "";
  }
  if (!choice.dir.empty() || env("TAUGUARD_SECURITY_DIR")) {
    const std::string dir =
        fs::absolute(choice.dir.empty() ? env("TAUGUARD_SECURITY_DIR") : choice.dir).string();
    for (const char* id : kIdentities) dds::securityFiles(dir, id);  // names the missing file
    return dir;
  }
  const std::string dir = defaultSecurityDir();
  ensureCredentials(dir, out);
  return dir;
}

}  // namespace tauguard::launch
