#pragma once
/// \file
/// What an MCAP recording's bytes are: per topic, the messages and their CDR bytes, and what
/// zstd makes of each topic's records alone (chunks of the same size, the same level); and
/// trials of other zstd levels and chunk sizes on the file's own record stream (compressed
/// size, CPU time), projected to a file per minute. `tauguard bench recording` prints it
/// (docs/viz.md, "Size").

#include <cstdint>
#include <string>
#include <vector>

namespace tauguard::record {

struct TopicSize {
  std::string topic;
  std::uint64_t messages = 0;
  std::uint64_t message_bytes = 0;     ///< the CDR payloads
  std::uint64_t record_bytes = 0;      ///< the Message records (payload + 31 bytes of header)
  std::uint64_t compressed_bytes = 0;  ///< the records alone, zstd at the analysis' level
};

struct CompressionTrial {
  int level = 3;
  std::size_t chunk_size = 0;
  std::uint64_t input_bytes = 0, output_bytes = 0;  ///< of the records tried
  double cpu_s = 0;                                 ///< this thread's CPU time compressing
  double ratio() const {
    return input_bytes ? static_cast<double>(output_bytes) / static_cast<double>(input_bytes) : 0;
  }
};

struct RecordingSize {
  std::string path;
  std::uint64_t file_bytes = 0;
  std::uint64_t messages = 0;
  std::uint64_t record_bytes = 0;  ///< every Message record, uncompressed
  double duration_s = 0;           ///< the busiest topic's first to last log time
  std::vector<TopicSize> topics;   ///< by size of compressed bytes, largest first
  std::vector<CompressionTrial> trials;
  CompressionTrial reference;  ///< the analysis' level and chunk size on the trials' windows
  /// MB (10^6 bytes) of file per minute of recording.
  double megabytesPerMinute() const {
    return duration_s > 0 ? static_cast<double>(file_bytes) / 1e6 / duration_s * 60.0 : 0;
  }
  /// A trial's file per minute: this file's, scaled by the trial's ratio over the reference's
  /// (the same windows at the analysis' level and chunk size; windows can be calmer or busier
  /// than the file on average, the ratio of ratios is not).
  double projectedMegabytesPerMinute(const CompressionTrial& t) const;
};

/// Reads \p path (readMcap) and measures it: per topic at \p level and \p chunk_size, and one
/// trial per (level, chunk size) of \p levels x \p chunk_sizes on about \p trial_bytes of the
/// interleaved record stream, in 16 MiB windows spread evenly over the file (0: all of it). \throws std::runtime_error for a damaged file.
RecordingSize analyseRecording(const std::string& path, int level, std::size_t chunk_size,
                               const std::vector<int>& levels,
                               const std::vector<std::size_t>& chunk_sizes,
                               std::uint64_t trial_bytes);

}  // namespace tauguard::record
