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

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "writer_pin.hpp"

namespace tauguard::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The DDS partitions (DESIGN.md §2, docs/dds.md "Observers", "The collision server's states").
/// The control partition (the default one) carries the loop: its writers have only the loop's
/// own readers. The observers' partition carries a copy of each 1 kHz control stream, published
/// by the control processes off their loop (observer_copy.hpp), for the monitor, the viewer and
/// the recorder: a reader there never matches a control writer, so an observer adds nothing to
/// the loop's sends. The deferred partition carries the bridge's joint_state written once the
/// loop's round trip is done (its command in), for the collision server and the obstacle
/// sources' simulation clock: readers off the critical path, whose send would otherwise delay
/// the controller's state.
enum class Partition { Control, Observers, Deferred };

/// The profiles (data_writer and data_reader of that name in the profiles file) whose partition
/// the observers' and the deferred publisher and subscriber take.
inline constexpr const char* kObserversProfile = "observers";
inline constexpr const char* kDeferredProfile = "deferred";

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
  /// The operator's choice of the legitimate writer of a control stream (--trust-writer
  /// TOPIC=GUID): topic -> writer GUID. Without one, the writer is pinned by participant name
  /// (services/dds/writer_pin.hpp).
  std::vector<std::pair<std::string, Guid>> trusted_writers;
};

/// The files of one identity in a credentials folder (scripts/make_security.sh's layout).
struct SecurityFiles {
  std::string identity_ca, permissions_ca, governance;  ///< shared by every identity
  std::string certificate, private_key, permissions;    ///< the identity's own
};

/// The credential files of \p identity in \p dir (absolute paths).
/// \throws DdsError naming the first missing file.
SecurityFiles securityFiles(const std::string& dir, const std::string& identity);

/// The writer GUID the operator trusts for \p topic, if any.
std::optional<Guid> trustedWriter(const DdsOptions& options, const std::string& topic);

/// The writer pin of control stream \p topic: its legitimate writer's participant names, or the
/// writer the operator trusts (--trust-writer).
inline WriterPin controlStreamPin(const DdsOptions& options, const std::string& topic) {
  return WriterPin(topic, legitimateWriterNames(topic), trustedWriter(options, topic));
}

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
/// The participant's DDS name is \p process_name (the names the launcher gives the processes):
/// readers of the control streams pin their legitimate writer by it (writer_pin.hpp), and
/// discovery tells them the participant name of every writer they match.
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
  /// The publisher and the subscriber of \p partition; those of the observers' and the deferred
  /// partitions (from the profiles "observers" and "deferred") created on first use.
  /// \throws DdsError when the profiles file has no such profile or it names no partition.
  eprosima::fastdds::dds::Publisher* publisher(Partition partition);
  eprosima::fastdds::dds::Subscriber* subscriber(Partition partition);
  const DdsOptions& options() const { return options_; }
  const std::string& name() const { return name_; }
  /// The DDS Security identity, empty when security is off.
  const std::string& securityIdentity() const { return identity_; }

  using Prefix = std::array<std::uint8_t, 12>;
  /// The name of the participant with GUID prefix \p prefix, from discovery; empty if unknown.
  std::string participantName(const Prefix& prefix) const;
  /// Called (discovery thread) for every participant discovered, with its prefix and name;
  /// returns an id for removeNameObserver. Observers must be removed before they die.
  int addNameObserver(std::function<void(const Prefix&, const std::string&)> observer);
  void removeNameObserver(int id);
  /// This participant's GUID prefix.
  Prefix prefix() const;

 private:
  class Discovery;
  friend class Discovery;
  void discovered(const Prefix& prefix, const std::string& name);
  mutable std::mutex names_mutex_;
  std::map<Prefix, std::string> names_;
  std::map<int, std::function<void(const Prefix&, const std::string&)>> observers_;
  int next_observer_ = 0;
  std::unique_ptr<Discovery> discovery_;

  DdsOptions options_;
  std::string name_;
  std::string identity_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex partitions_mutex_;
  /// The observers' and the deferred partitions' (index Partition - 1), created on first use.
  std::array<eprosima::fastdds::dds::Publisher*, 2> partition_publishers_{};
  std::array<eprosima::fastdds::dds::Subscriber*, 2> partition_subscribers_{};
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace tauguard::dds
