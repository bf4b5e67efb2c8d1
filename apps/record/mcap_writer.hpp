#pragma once
/// \file
/// An MCAP file writer, written to the MCAP specification (version 0, mcap.dev/spec): no
/// packaged C++ MCAP library exists in Debian 12. The file is
///   magic, Header, Schema and Channel records (as they are added), Chunks (each followed by
///   one MessageIndex per channel it holds), DataEnd, the summary (Schemas, Channels,
///   Statistics, ChunkIndexes), the summary offsets, Footer, magic,
/// so readers can seek by time (the chunk and message indexes) without reading every chunk.
/// Chunks are compressed with zstd or lz4 (frame format), or stored. CRCs (CRC-32, the
/// zlib/ISO-HDLC polynomial) are written for every chunk's records and for the summary.
/// tests/apps/viz proves the files with the reference reader, @mcap/core.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace tauguard::record {

enum class Compression { kZstd, kLz4, kNone };

/// "zstd", "lz4" or "none"; \throws std::invalid_argument otherwise.
Compression compressionFromName(const std::string& name);

/// CRC-32 (reflected, polynomial 0xEDB88320, initial and final xor 0xFFFFFFFF), continued
/// from \p crc (0 to start).
std::uint32_t crc32(std::uint32_t crc, const std::uint8_t* data, std::size_t size);

class McapWriter {
 public:
  /// The defaults of `tauguard record` and the demo's run.mcap (docs/viz.md: measured with
  /// `tauguard bench recording`).
  static constexpr std::size_t kDefaultChunkSize = 1u << 20;
  static constexpr int kDefaultZstdLevel = 3;

  /// Opens \p path for writing and writes the magic and the Header (profile "" : not ROS).
  /// \p chunk_size: uncompressed bytes of messages after which a chunk is closed;
  /// \p zstd_level: zstd's compression level (1-19; kZstd only).
  /// \throws std::runtime_error naming the file if it cannot be opened.
  McapWriter(const std::string& path, Compression compression,
             std::size_t chunk_size = kDefaultChunkSize, int zstd_level = kDefaultZstdLevel);
  /// Closes the file (close()) if it was not closed.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Adds a schema (e.g. encoding "omgidl", the IDL text; "jsonschema", a JSON schema);
  /// returns its id (from 1).
  std::uint16_t addSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  /// Adds a channel on \p schema_id (0: no schema) with \p message_encoding ("cdr", "json").
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  /// Appends a message to the open chunk (closing it when it reaches the chunk size).
  /// \p log_time: when it was received, \p publish_time: when it was published [ns].
  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
             const std::uint8_t* data, std::size_t size);
  /// Writes the last chunk, the summary and the footer; \throws std::runtime_error on a write
  /// error (disk full).
  void close();

  std::uint64_t messageCount() const { return message_count_; }
  /// Bytes written to the file so far.
  std::uint64_t bytesWritten() const { return offset_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
    std::uint32_t sequence = 0;
    std::uint64_t count = 0;
    /// (log_time, offset in the open chunk's records) of this channel's messages in the chunk.
    std::vector<std::pair<std::uint64_t, std::uint64_t>> index;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, chunk_offset, chunk_length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length, compressed_size, uncompressed_size;
  };

  void flushChunk();
  void out(const std::vector<std::uint8_t>& bytes);
  void writeSummary();

  std::FILE* file_ = nullptr;
  std::string path_;
  Compression compression_;
  std::size_t chunk_size_;
  int zstd_level_;
  void* zstd_ = nullptr;  ///< ZSTD_CCtx, made once (ZSTD_compress would make one a chunk)
  std::uint64_t offset_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<std::uint8_t> chunk_;       ///< the open chunk's uncompressed records
  std::vector<std::uint8_t> compressed_;  ///< compression buffer
  std::vector<std::uint8_t> record_;      ///< a record being built
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0, message_count_ = 0;
  bool closed_ = false;
};

}  // namespace tauguard::record
