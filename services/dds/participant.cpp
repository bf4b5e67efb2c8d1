#include "participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastrtps/config.h>

#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "services/common/cli_args.hpp"
#include "services/common/paths.hpp"

namespace tauguard::dds {

using namespace eprosima::fastdds::dds;

DdsOptions ddsOptions(int& argc, char** argv) {
  DdsOptions o;
  o.profiles_file = configDir() + "/dds_profiles.xml";
  auto parseDomain = [](const std::string& text, const std::string& from) {
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || v < 0 || v > 232)
      throw std::invalid_argument(from + ": domain id must be an integer in 0..232, got '" + text +
                                  "'");
    return static_cast<int>(v);
  };
  if (const char* e = std::getenv("TAUGUARD_DOMAIN_ID"); e && *e)
    o.domain_id = parseDomain(e, "TAUGUARD_DOMAIN_ID");
  if (const char* e = std::getenv("TAUGUARD_DDS_PROFILES"); e && *e) o.profiles_file = e;
  if (const char* e = std::getenv("TAUGUARD_PARTICIPANT_PROFILE"); e && *e)
    o.participant_profile = e;
  if (const char* e = std::getenv("TAUGUARD_SECURITY_DIR"); e && *e) o.security_dir = e;
  if (const char* e = std::getenv("TAUGUARD_SECURITY_IDENTITY"); e && *e) o.security_identity = e;
  consumeOptions(argc, argv, [&](const std::string& a, auto value) {
    if (a == "--domain")
      o.domain_id = parseDomain(value(), "--domain");
    else if (a == "--profiles")
      o.profiles_file = value();
    else if (a == "--participant-profile")
      o.participant_profile = value();
    else if (a == "--security")
      o.security_dir = value();
    else if (a == "--security-identity")
      o.security_identity = value();
    else if (a == "--trust-writer") {
      const std::string v = value();
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0)
        throw std::invalid_argument("--trust-writer: expected TOPIC=GUID, got '" + v + "'");
      const std::string topic = v.substr(0, eq);
      if (topic != "torque_command" && topic != "joint_state" && topic != "contact_pairs")
        throw std::invalid_argument("--trust-writer: '" + topic +
                                    "' is not a control stream (torque_command, joint_state, "
                                    "contact_pairs)");
      try {
        o.trusted_writers.emplace_back(topic, parseGuid(v.substr(eq + 1)));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--trust-writer: ") + e.what());
      }
    } else
      return false;
    return true;
  });
  return o;
}

const char* ddsOptionsHelp() {
  return "DDS options (also from the environment):\n"
         "  --domain N                   DDS domain id (TAUGUARD_DOMAIN_ID, default 0)\n"
         "  --profiles FILE              Fast DDS XML profiles (TAUGUARD_DDS_PROFILES, default "
         "config/dds_profiles.xml)\n"
         "  --participant-profile NAME   participant profile (TAUGUARD_PARTICIPANT_PROFILE, "
         "default tauguard_local:\n"
         "                               UDP on loopback; tauguard_network for several hosts)\n"
         "  --security DIR               DDS Security on (TAUGUARD_SECURITY_DIR): authentication, "
         "access control and\n"
         "                               encryption with the credentials scripts/make_security.sh "
         "DIR wrote\n"
         "  --security-identity NAME     identity in DIR (TAUGUARD_SECURITY_IDENTITY, default: the "
         "process name)\n"
         "  --trust-writer TOPIC=GUID    accept TOPIC (torque_command, joint_state, contact_pairs) "
         "only from this\n"
         "                               writer (the GUID the alarm prints), whatever its "
         "participant name: the\n"
         "                               operator's choice when two candidates appear at once "
         "(repeatable)\n";
}

namespace {

bool validIdentity(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

/// Sets (replaces or appends) one property of the participant QoS.
void setProperty(DomainParticipantQos& qos, const std::string& name, const std::string& value) {
  for (auto& p : qos.properties().properties())
    if (p.name() == name) {
      p.value() = value;
      return;
    }
  qos.properties().properties().emplace_back(name, value);
}

}  // namespace

std::optional<Guid> trustedWriter(const DdsOptions& options, const std::string& topic) {
  std::optional<Guid> g;
  for (const auto& [t, guid] : options.trusted_writers)
    if (t == topic) {
      if (g && *g != guid)
        throw std::invalid_argument("--trust-writer: two writers named for " + topic + " (" +
                                    guidText(*g) + ", " + guidText(guid) + ")");
      g = guid;
    }
  return g;
}

/// Discovery callbacks (Fast DDS's discovery thread): the names of the participants, by GUID
/// prefix, for the readers' writer pins.
class Participant::Discovery : public DomainParticipantListener {
 public:
  explicit Discovery(Participant& p) : p_(p) {}
  void on_participant_discovery(
      DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    if (info.status != S::DISCOVERED_PARTICIPANT && info.status != S::CHANGED_QOS_PARTICIPANT)
      return;  // a participant that left keeps its name: its writers' counts stay named
    Prefix prefix;
    std::copy(std::begin(info.info.m_guid.guidPrefix.value),
              std::end(info.info.m_guid.guidPrefix.value), prefix.begin());
    p_.discovered(prefix, info.info.m_participantName.to_string());
  }

 private:
  Participant& p_;
};

void Participant::discovered(const Prefix& prefix, const std::string& name) {
  std::lock_guard<std::mutex> lock(names_mutex_);
  names_[prefix] = name;
  for (auto& [id, f] : observers_) f(prefix, name);
}

std::string Participant::participantName(const Prefix& prefix) const {
  std::lock_guard<std::mutex> lock(names_mutex_);
  const auto it = names_.find(prefix);
  return it == names_.end() ? std::string() : it->second;
}

int Participant::addNameObserver(std::function<void(const Prefix&, const std::string&)> f) {
  std::lock_guard<std::mutex> lock(names_mutex_);
  observers_[next_observer_] = std::move(f);
  return next_observer_++;
}

void Participant::removeNameObserver(int id) {
  std::lock_guard<std::mutex> lock(names_mutex_);
  observers_.erase(id);
}

Participant::Prefix Participant::prefix() const {
  Prefix p;
  const auto& g = participant_->guid().guidPrefix.value;
  std::copy(std::begin(g), std::end(g), p.begin());
  return p;
}

SecurityFiles securityFiles(const std::string& dir, const std::string& identity) {
  namespace fs = std::filesystem;
  if (!validIdentity(identity))
    throw DdsError("DDS Security: identity '" + identity +
                   "' is not a name (letters, digits, _ and - only)");
  std::error_code ec;
  const fs::path root = fs::absolute(dir, ec);
  if (ec || !fs::is_directory(root))
    throw DdsError("DDS Security: " + dir +
                   ": no such credentials folder (generate it with scripts/make_security.sh " +
                   dir + ")");
  if (!fs::is_directory(root / identity))
    throw DdsError("DDS Security: no identity '" + identity + "' in " + root.string() + " (" +
                   (root / identity).string() +
                   " is missing; scripts/make_security.sh makes one per "
                   "config/security/permissions/<name>.xml; "
                   "--security-identity NAME chooses another)");
  auto file = [&](const fs::path& p) {
    std::ifstream in(p);
    if (!fs::is_regular_file(p) || !in)
      throw DdsError("DDS Security: " + p.string() + ": " +
                     (fs::exists(p) ? "cannot be read" : "missing") + " (identity '" + identity +
                     "'; scripts/make_security.sh " + root.string() + " writes it)");
    return p.string();
  };
  SecurityFiles f;
  f.identity_ca = file(root / "identity_ca.pem");
  f.permissions_ca = file(root / "permissions_ca.pem");
  f.governance = file(root / "governance.p7s");
  f.certificate = file(root / identity / "cert.pem");
  f.private_key = file(root / identity / "key.pem");
  f.permissions = file(root / identity / "permissions.p7s");
  return f;
}

Participant::Participant(const DdsOptions& options, const std::string& process_name)
    : options_(options), name_(process_name) {
  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(options.profiles_file) != ReturnCode_t::RETCODE_OK)
    throw DdsError(options.profiles_file +
                   ": cannot load Fast DDS XML profiles (missing file or invalid XML; Fast DDS "
                   "logs the reason)");
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK)
    throw DdsError("create participant: no participant profile '" + options.participant_profile +
                   "' in " + options.profiles_file);
  if (!options.security_dir.empty()) {
#if HAVE_SECURITY
    identity_ = options.security_identity.empty() ? process_name : options.security_identity;
    const SecurityFiles f = securityFiles(options.security_dir, identity_);
    const std::string auth = "dds.sec.auth.builtin.PKI-DH.",
                      access = "dds.sec.access.builtin.Access-Permissions.";
    setProperty(qos, "dds.sec.auth.plugin", "builtin.PKI-DH");
    setProperty(qos, auth + "identity_ca", "file://" + f.identity_ca);
    setProperty(qos, auth + "identity_certificate", "file://" + f.certificate);
    setProperty(qos, auth + "private_key", "file://" + f.private_key);
    setProperty(qos, "dds.sec.access.plugin", "builtin.Access-Permissions");
    setProperty(qos, access + "permissions_ca", "file://" + f.permissions_ca);
    setProperty(qos, access + "governance", "file://" + f.governance);
    setProperty(qos, access + "permissions", "file://" + f.permissions);
    setProperty(qos, "dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
#else
    throw DdsError("DDS Security requested (" + options.security_dir +
                   ") but this Fast DDS was built without security (-DSECURITY=ON)");
#endif
  }
  qos.name(process_name);
  discovery_ = std::make_unique<Discovery>(*this);
  participant_ = factory->create_participant(static_cast<DomainId_t>(options.domain_id), qos,
                                             discovery_.get(), StatusMask::none());
  if (!participant_) {
    std::string what = "create participant: profile '" + options.participant_profile + "' in " +
                       options.profiles_file + " on domain " + std::to_string(options.domain_id) +
                       " failed";
    if (!identity_.empty())
      what += " with DDS Security identity '" + identity_ + "' from " + options.security_dir +
              " (Fast DDS logs the reason: a certificate not from the identity CA, a document not "
              "signed by the permissions CA, a"
              " permissions subject that is not the certificate's, or no grant for this domain)";
    throw DdsError(what);
  }
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  if (!publisher_) throw DdsError("create publisher failed");
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!subscriber_) throw DdsError("create subscriber failed");
}

Participant::~Participant() {
  if (participant_) {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

namespace {
/// The profile of a partition other than the control one, and what it is for (errors).
struct PartitionProfile {
  const char* profile;
  const char* what;
};
PartitionProfile partitionProfile(Partition partition) {
  if (partition == Partition::Observers)
    return {kObserversProfile, "the observers' partition, docs/dds.md \"Observers\""};
  return {kDeferredProfile,
          "the deferred partition, docs/dds.md \"The collision server's states\""};
}
}  // namespace

Publisher* Participant::publisher(Partition partition) {
  if (partition == Partition::Control) return publisher_;
  std::lock_guard<std::mutex> lock(partitions_mutex_);
  Publisher*& made = partition_publishers_[static_cast<std::size_t>(partition) - 1];
  if (made) return made;
  const PartitionProfile p = partitionProfile(partition);
  PublisherQos qos;
  if (participant_->get_publisher_qos_from_profile(p.profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError(options_.profiles_file + ": no data_writer profile '" + p.profile + "' (" +
                   p.what + ")");
  if (qos.partition().empty())
    throw DdsError(options_.profiles_file + ": profile '" + p.profile + "' names no partition (" +
                   p.what + "): its writers would reach the control readers");
  made = participant_->create_publisher(qos);
  if (!made) throw DdsError(std::string("create the publisher of ") + p.what + " failed");
  return made;
}

Subscriber* Participant::subscriber(Partition partition) {
  if (partition == Partition::Control) return subscriber_;
  std::lock_guard<std::mutex> lock(partitions_mutex_);
  Subscriber*& made = partition_subscribers_[static_cast<std::size_t>(partition) - 1];
  if (made) return made;
  const PartitionProfile p = partitionProfile(partition);
  SubscriberQos qos;
  if (participant_->get_subscriber_qos_from_profile(p.profile, qos) != ReturnCode_t::RETCODE_OK)
    throw DdsError(options_.profiles_file + ": no data_reader profile '" + p.profile + "' (" +
                   p.what + ")");
  if (qos.partition().empty())
    throw DdsError(options_.profiles_file + ": profile '" + p.profile + "' names no partition (" +
                   p.what + "): its readers would read the control writers");
  made = participant_->create_subscriber(qos);
  if (!made) throw DdsError(std::string("create the subscriber of ") + p.what + " failed");
  return made;
}

Topic* Participant::topic(const std::string& name, TypeSupport type) {
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
    throw DdsError("register type " + type.get_type_name() + " for topic " + name + " failed");
  Topic* t = participant_->create_topic(name, type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("create topic " + name + " failed");
  topics_[name] = t;
  return t;
}

}  // namespace tauguard::dds
