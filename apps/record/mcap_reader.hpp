#pragma once
/// \file
/// Reads the messages of an MCAP file in file order (what `tauguard replay` needs): the data
/// section's Schema, Channel and Message records, chunks decompressed (zstd, lz4, none) and
/// their CRC checked. Stops at DataEnd. Errors name the file, the byte offset and the reason.

#include <cstdint>
#include <functional>
#include <map>
#include <string>

namespace tauguard::record {

struct McapChannel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding, schema_name, schema_encoding;
};

struct McapMessage {
  const McapChannel* channel = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// Calls \p on_message for every message of \p path in file order; \p on_message returns false
/// to stop. \throws std::runtime_error (file, offset, reason) for a file that is not MCAP or is
/// damaged.
void readMcap(const std::string& path, const std::function<bool(const McapMessage&)>& on_message);

}  // namespace tauguard::record
