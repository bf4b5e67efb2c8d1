#include "participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <cstdlib>
#include <cstring>
#include <vector>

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
      throw std::invalid_argument(from + ": domain id must be an integer in 0..232, got '" + text + "'");
    return static_cast<int>(v);
  };
  if (const char* e = std::getenv("TAUGUARD_DOMAIN_ID"); e && *e) o.domain_id = parseDomain(e, "TAUGUARD_DOMAIN_ID");
  if (const char* e = std::getenv("TAUGUARD_DDS_PROFILES"); e && *e) o.profiles_file = e;
  if (const char* e = std::getenv("TAUGUARD_PARTICIPANT_PROFILE"); e && *e) o.participant_profile = e;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(name) + " needs a value");
      return argv[++i];
    };
    if (a == "--domain") o.domain_id = parseDomain(value("--domain"), "--domain");
    else if (a == "--profiles") o.profiles_file = value("--profiles");
    else if (a == "--participant-profile") o.participant_profile = value("--participant-profile");
    else rest.push_back(argv[i]);
  }
  for (std::size_t i = 0; i < rest.size(); ++i) argv[i] = rest[i];
  argc = static_cast<int>(rest.size());
  return o;
}

const char* ddsOptionsHelp() {
  return "DDS options (also from the environment):\n"
         "  --domain N                   DDS domain id (TAUGUARD_DOMAIN_ID, default 0)\n"
         "  --profiles FILE              Fast DDS XML profiles (TAUGUARD_DDS_PROFILES, default config/dds_profiles.xml)\n"
         "  --participant-profile NAME   participant profile (TAUGUARD_PARTICIPANT_PROFILE, default tauguard_local:\n"
         "                               loopback + shared memory; tauguard_network for several hosts)\n";
}

Participant::Participant(const DdsOptions& options, const std::string& process_name) : options_(options), name_(process_name) {
  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(options.profiles_file) != ReturnCode_t::RETCODE_OK)
    throw DdsError(options.profiles_file + ": cannot load Fast DDS XML profiles (missing file or invalid XML; Fast DDS logs the reason)");
  participant_ = factory->create_participant_with_profile(static_cast<DomainId_t>(options.domain_id), options.participant_profile);
  if (!participant_)
    throw DdsError("create participant: profile '" + options.participant_profile + "' in " + options.profiles_file +
                   " on domain " + std::to_string(options.domain_id) + " failed");
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  if (!publisher_) throw DdsError("create publisher failed");
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!subscriber_) throw DdsError("create subscriber failed");
}

Participant::~Participant() {
  if (participant_) {
    participant_->delete_contained_entities();
    DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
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
