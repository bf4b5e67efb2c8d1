#pragma once
/// \file
/// Records tauguard topics into an MCAP file: a TopicTap whose samples go into an McapWriter.
/// Each topic is a channel named after it, message encoding "cdr", its schema the IDL type
/// (schema encoding "omgidl", the whole idl/tauguard_msgs.idl as data, the type's fully
/// qualified name as the schema name). Log time: receipt (CLOCK_REALTIME); publish time: the
/// writer's source timestamp. Used by `tauguard record` and `tauguard demo` (run.mcap).

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "apps/record/mcap_writer.hpp"
#include "apps/record/rate_cap.hpp"
#include "apps/record/topic_tap.hpp"

namespace tauguard::record {

/// `--compact`: the contact reports (~45 pairs of incompressible doubles, ~225 MB a minute at
/// 1 kHz) at 25 Hz; states, commands and the rest complete (docs/viz.md, "Size").
inline constexpr const char* kCompactTopic = "contact_pairs";
inline constexpr double kCompactRateHz = 25;

class McapRecorder {
 public:
  /// Opens \p path and subscribes to \p topics on \p participant (outliving the recorder);
  /// \p chunk_size and \p zstd_level as McapWriter's; \p max_rate_hz: a rate cap per topic
  /// (RateCap on the samples' source time; topics not named: every sample).
  McapRecorder(dds::Participant& participant, const std::string& path, Compression compression,
               const std::vector<TopicInfo>& topics = allTopics(),
               std::size_t chunk_size = McapWriter::kDefaultChunkSize,
               int zstd_level = McapWriter::kDefaultZstdLevel,
               const std::map<std::string, double>& max_rate_hz = {});
  /// Closes the file if close() was not called.
  ~McapRecorder();
  /// Stops recording and writes the summary; \throws std::runtime_error on a write error.
  void close();
  /// Writers matched on \p topic (0 if not recorded).
  int matched(const std::string& topic) const;
  std::uint64_t messages();
  /// Samples of topic \p i (the tap's order) left out by its rate cap.
  std::uint64_t decimated(std::size_t i);
  std::uint64_t bytes();

 private:
  std::mutex mutex_;
  std::unique_ptr<McapWriter> writer_;
  std::vector<std::uint16_t> channels_;
  std::vector<RateCap> caps_;
  std::vector<std::uint64_t> decimated_;
  std::unique_ptr<TopicTap> tap_;
  std::string error_;  ///< the first write error (disk full), reported by close()
};

}  // namespace tauguard::record
