#pragma once
/// \file
/// DDS Security on by default for the commands that run the system (`tauguard demo`,
/// `experiment`, `soak`, `bench latency`; issue 13 §4, docs/security.md): the credentials come
/// from `--security DIR` or TAUGUARD_SECURITY_DIR, else from a private folder of the user's,
/// generated on first use by scripts/make_security.sh (mode 0700, the CA keys apart in its
/// private/). `--insecure` turns security off and says so on every run.

#include <iosfwd>
#include <string>

namespace tauguard::launch {

/// What the command line said about security.
struct SecurityChoice {
  bool insecure = false;  ///< --insecure
  std::string dir;        ///< --security DIR ("" = not given)
};

/// Consumes \p arg if it is --insecure or --security (then \p value() gives DIR); returns
/// whether it was one of them.
template <typename Value>
bool parseSecurityOption(const std::string& arg, Value&& value, SecurityChoice& choice) {
  if (arg == "--insecure") {
    choice.insecure = true;
    return true;
  }
  if (arg == "--security") {
    choice.dir = value();
    return true;
  }
  return false;
}

/// Help lines for the two options.
const char* securityOptionsHelp();

/// The default credentials folder: $TAUGUARD_SECURITY_HOME, else $XDG_DATA_HOME/tauguard/security,
/// else $HOME/.local/share/tauguard/security. \throws std::runtime_error without HOME.
std::string defaultSecurityDir();

/// Makes sure \p dir holds credentials (the two CAs, the governance, the identities): if it does
/// not have them, runs scripts/make_security.sh into it (saying so on \p out) and makes \p dir
/// mode 0700. \throws std::runtime_error naming the folder and the script's output if it fails.
void ensureCredentials(const std::string& dir, std::ostream& out);

/// The credentials folder for \p choice (absolute), or "" when --insecure (a warning on \p out):
/// --security DIR (checked, never generated), else TAUGUARD_SECURITY_DIR, else the default
/// folder (generated on first use). \p command names the command in messages.
/// \throws std::runtime_error (conflicting options, a DIR without credentials).
std::string resolveSecurity(const SecurityChoice& choice, const std::string& command,
                            std::ostream& out);

}  // namespace tauguard::launch
