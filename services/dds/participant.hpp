#pragma once
/// \file
/// One Fast DDS DomainParticipant per process, created from the XML profiles file, and the
/// typed endpoints built on it. QoS comes only from the profiles (by topic name); nothing
/// here sets QoS in code.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <memory>
#include <stdexcept>
#include <string>

namespace tauguard::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Which DDS domain, profiles file and participant profile a process uses, and its DDS
/// Security credentials if any. From the command line (--domain, --profiles,
/// --participant-profile, --security, --security-identity) or the environment
/// (TAUGUARD_DOMAIN_ID, TAUGUARD_DDS_PROFILES, TAUGUARD_PARTICIPANT_PROFILE,
/// TAUGUARD_SECURITY_DIR, TAUGUARD_SECURITY_IDENTITY); defaults: domain 0,
/// config/dds_profiles.xml, tauguard_local, no security.
struct DdsOptions {
  int domain_id = 0;
  std::string profiles_file;
  std::string participant_profile = "tauguard_local";
  /// DDS Security on when set: the folder scripts/make_security.sh wrote (docs/security.md).
  std::string security_dir;
  /// The identity in security_dir (security_dir/<identity>/...); empty: the process name.
  std::string security_identity;
};

/// The files of one identity in a credentials folder (scripts/make_security.sh's layout).
struct SecurityFiles {
  std::string identity_ca, permissions_ca, governance;  ///< shared by every identity
  std::string certificate, private_key, permissions;    ///< the identity's own
};

/// The credential files of \p identity in \p dir (absolute paths).
/// \throws DdsError naming the first missing file.
SecurityFiles securityFiles(const std::string& dir, const std::string& identity);

/// Fills DdsOptions from the environment, then consumes the DDS options from argv (they are
/// removed, so the caller parses the rest). \throws std::invalid_argument on a bad value.
DdsOptions ddsOptions(int& argc, char** argv);

/// Help text for the options above.
const char* ddsOptionsHelp();

/// The process's participant, with one publisher, one subscriber and its topics.
/// Construction steps are checked and throw DdsError naming the step; the destructor deletes
/// every contained entity, then the participant. With options.security_dir set, the
/// participant QoS of the profile gets Fast DDS's builtin security plugins (PKI-DH
/// authentication, Access-Permissions, AES-GCM-GMAC) with the identity's files.
class Participant {
 public:
  Participant(const DdsOptions& options, const std::string& process_name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// The topic of that name, created (and its type registered) on first use.
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       eprosima::fastdds::dds::TypeSupport type);

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  const DdsOptions& options() const { return options_; }
  const std::string& name() const { return name_; }
  /// The DDS Security identity, empty when security is off.
  const std::string& securityIdentity() const { return identity_; }

 private:
  DdsOptions options_;
  std::string name_;
  std::string identity_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace tauguard::dds
