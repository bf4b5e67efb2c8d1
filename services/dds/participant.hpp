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

/// Which DDS domain, profiles file and participant profile a process uses. From the command
/// line (--domain, --profiles, --participant-profile) or the environment
/// (TAUGUARD_DOMAIN_ID, TAUGUARD_DDS_PROFILES, TAUGUARD_PARTICIPANT_PROFILE); defaults:
/// domain 0, config/dds_profiles.xml, tauguard_local.
struct DdsOptions {
  int domain_id = 0;
  std::string profiles_file;
  std::string participant_profile = "tauguard_local";
};

/// Fills DdsOptions from the environment, then consumes the DDS options from argv (they are
/// removed, so the caller parses the rest). \throws std::invalid_argument on a bad value.
DdsOptions ddsOptions(int& argc, char** argv);

/// Help text for the options above.
const char* ddsOptionsHelp();

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The process's participant, with one publisher, one subscriber and its topics.
/// Construction steps are checked and throw DdsError naming the step; the destructor deletes
/// every contained entity, then the participant.
class Participant {
 public:
  Participant(const DdsOptions& options, const std::string& process_name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// The topic of that name, created (and its type registered) on first use.
  eprosima::fastdds::dds::Topic* topic(const std::string& name, eprosima::fastdds::dds::TypeSupport type);

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  const DdsOptions& options() const { return options_; }
  const std::string& name() const { return name_; }

 private:
  DdsOptions options_;
  std::string name_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace tauguard::dds
