#include "mcap_writer.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <array>
#include <cstring>
#include <stdexcept>

namespace tauguard::record {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Record opcodes (MCAP spec).
enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian field encoders: the spec's primitive types.
void u8(std::vector<std::uint8_t>& b, std::uint8_t v) {
  b.push_back(v);
}
void u16(std::vector<std::uint8_t>& b, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void u32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void u64(std::vector<std::uint8_t>& b, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put32At(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put64At(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void bytes(std::vector<std::uint8_t>& b, const void* p, std::size_t n) {
  const auto* c = static_cast<const std::uint8_t*>(p);
  b.insert(b.end(), c, c + n);
}
/// string: uint32 length prefix, then the bytes.
void str(std::vector<std::uint8_t>& b, const std::string& s) {
  u32(b, static_cast<std::uint32_t>(s.size()));
  bytes(b, s.data(), s.size());
}
void stringMap(std::vector<std::uint8_t>& b, const std::map<std::string, std::string>& m) {
  const std::size_t at = b.size();
  u32(b, 0);
  for (const auto& [k, v] : m) {
    str(b, k);
    str(b, v);
  }
  put32At(b, at, static_cast<std::uint32_t>(b.size() - at - 4));
}
/// Starts a record (opcode, length to be patched); returns where the length is.
std::size_t begin(std::vector<std::uint8_t>& b, std::uint8_t op) {
  u8(b, op);
  const std::size_t at = b.size();
  u64(b, 0);
  return at;
}
void end(std::vector<std::uint8_t>& b, std::size_t at) {
  put64At(b, at, b.size() - at - 8);
}

const char* compressionName(Compression c) {
  switch (c) {
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
    case Compression::kNone:
      return "";
  }
  return "";
}

std::array<std::uint32_t, 256> crcTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

}  // namespace

Compression compressionFromName(const std::string& name) {
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  if (name == "none") return Compression::kNone;
  throw std::invalid_argument("compression '" + name + "': expected zstd, lz4 or none");
}

std::uint32_t crc32(std::uint32_t crc, const std::uint8_t* data, std::size_t size) {
  static const std::array<std::uint32_t, 256> table = crcTable();
  crc ^= 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

McapWriter::McapWriter(const std::string& path, Compression compression, std::size_t chunk_size,
                       int zstd_level)
    : path_(path), compression_(compression), chunk_size_(chunk_size), zstd_level_(zstd_level) {
  if (zstd_level < 1 || zstd_level > ZSTD_maxCLevel())
    throw std::invalid_argument(path + ": zstd level " + std::to_string(zstd_level) +
                                " is not in 1-" + std::to_string(ZSTD_maxCLevel()));
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  if (compression_ == Compression::kZstd) {
    zstd_ = ZSTD_createCCtx();
    if (!zstd_) {
      std::fclose(file_);
      throw std::runtime_error(path + ": cannot create a zstd context");
    }
  }
  chunk_.reserve(chunk_size_ + (64 << 10));
  record_.reserve(64 << 10);
  std::vector<std::uint8_t> b;
  bytes(b, kMagic, sizeof kMagic);
  const std::size_t at = begin(b, kHeader);
  str(b, "");  // profile: none (the messages are plain OMG IDL / CDR, not ROS)
  str(b, "tauguard");
  end(b, at);
  out(b);
}

McapWriter::~McapWriter() {
  if (!closed_) {
    try {
      close();
    } catch (const std::exception&) {
      // The destructor cannot report it; close() called by the owner does.
    }
  }
  ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_));
}

void McapWriter::out(const std::vector<std::uint8_t>& b) {
  if (std::fwrite(b.data(), 1, b.size(), file_) != b.size())
    throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
  offset_ += b.size();
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, name, encoding, data});
  std::vector<std::uint8_t> b;
  const std::size_t at = begin(b, kSchema);
  u16(b, id);
  str(b, name);
  str(b, encoding);
  str(b, data);  // bytes: uint32 length prefix
  end(b, at);
  out(b);
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  Channel c;
  c.id = id;
  c.schema_id = schema_id;
  c.topic = topic;
  c.message_encoding = message_encoding;
  c.metadata = metadata;
  c.index.reserve(4096);
  channels_.push_back(std::move(c));
  std::vector<std::uint8_t> b;
  const std::size_t at = begin(b, kChannel);
  u16(b, id);
  u16(b, schema_id);
  str(b, topic);
  str(b, message_encoding);
  stringMap(b, metadata);
  end(b, at);
  out(b);
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                       const std::uint8_t* data, std::size_t size) {
  if (closed_) throw std::logic_error(path_ + ": write after close");
  Channel& c = channels_.at(channel_id);
  if (c.index.empty()) {
    bool first_in_chunk = true;
    for (const auto& other : channels_) first_in_chunk = first_in_chunk && other.index.empty();
    if (first_in_chunk) chunk_start_ = chunk_end_ = log_time;
  }
  if (message_count_ == 0) start_time_ = end_time_ = log_time;
  start_time_ = std::min(start_time_, log_time);
  end_time_ = std::max(end_time_, log_time);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  c.index.emplace_back(log_time, chunk_.size());
  const std::size_t at = begin(chunk_, kMessage);
  u16(chunk_, channel_id);
  u32(chunk_, c.sequence++);
  u64(chunk_, log_time);
  u64(chunk_, publish_time);
  bytes(chunk_, data, size);
  end(chunk_, at);
  ++c.count;
  ++message_count_;
  if (chunk_.size() >= chunk_size_) flushChunk();
}

void McapWriter::flushChunk() {
  if (chunk_.empty()) return;
  const std::uint32_t crc = crc32(0, chunk_.data(), chunk_.size());
  const std::uint8_t* payload = chunk_.data();
  std::size_t payload_size = chunk_.size();
  if (compression_ == Compression::kZstd) {
    compressed_.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n =
        ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_), compressed_.data(), compressed_.size(),
                          chunk_.data(), chunk_.size(), zstd_level_);
    if (ZSTD_isError(n)) throw std::runtime_error(path_ + ": zstd: " + ZSTD_getErrorName(n));
    payload = compressed_.data();
    payload_size = n;
  } else if (compression_ == Compression::kLz4) {
    compressed_.resize(LZ4F_compressFrameBound(chunk_.size(), nullptr));
    const std::size_t n = LZ4F_compressFrame(compressed_.data(), compressed_.size(), chunk_.data(),
                                             chunk_.size(), nullptr);
    if (LZ4F_isError(n)) throw std::runtime_error(path_ + ": lz4: " + LZ4F_getErrorName(n));
    payload = compressed_.data();
    payload_size = n;
  }
  ChunkIndex ci;
  ci.start_time = chunk_start_;
  ci.end_time = chunk_end_;
  ci.chunk_offset = offset_;
  ci.uncompressed_size = chunk_.size();
  ci.compressed_size = payload_size;
  record_.clear();
  const std::size_t at = begin(record_, kChunk);
  u64(record_, chunk_start_);
  u64(record_, chunk_end_);
  u64(record_, chunk_.size());
  u32(record_, crc);
  str(record_, compressionName(compression_));
  u64(record_, payload_size);  // records: uint64 length prefix
  bytes(record_, payload, payload_size);
  end(record_, at);
  out(record_);
  ci.chunk_length = record_.size();
  // One MessageIndex per channel with messages in this chunk.
  const std::uint64_t index_start = offset_;
  for (auto& c : channels_) {
    if (c.index.empty()) continue;
    ci.message_index_offsets[c.id] = offset_;
    record_.clear();
    const std::size_t mat = begin(record_, kMessageIndex);
    u16(record_, c.id);
    u32(record_, static_cast<std::uint32_t>(c.index.size() * 16));
    for (const auto& [t, off] : c.index) {
      u64(record_, t);
      u64(record_, off);
    }
    end(record_, mat);
    out(record_);
    c.index.clear();
  }
  ci.message_index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(ci));
  chunk_.clear();
}

void McapWriter::writeSummary() {
  std::vector<std::uint8_t> b;
  {
    const std::size_t at = begin(b, kDataEnd);
    u32(b, 0);  // data section CRC: not computed (optional in the spec)
    end(b, at);
  }
  out(b);
  const std::uint64_t summary_start = offset_;
  struct Group {
    std::uint8_t op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  std::vector<std::uint8_t> summary;
  auto group = [&](std::uint8_t op, auto&& fill) {
    const std::uint64_t start = summary_start + summary.size();
    fill();
    groups.push_back({op, start, summary_start + summary.size() - start});
  };
  group(kSchema, [&] {
    for (const auto& s : schemas_) {
      const std::size_t at = begin(summary, kSchema);
      u16(summary, s.id);
      str(summary, s.name);
      str(summary, s.encoding);
      str(summary, s.data);
      end(summary, at);
    }
  });
  group(kChannel, [&] {
    for (const auto& c : channels_) {
      const std::size_t at = begin(summary, kChannel);
      u16(summary, c.id);
      u16(summary, c.schema_id);
      str(summary, c.topic);
      str(summary, c.message_encoding);
      stringMap(summary, c.metadata);
      end(summary, at);
    }
  });
  group(kStatistics, [&] {
    const std::size_t at = begin(summary, kStatistics);
    u64(summary, message_count_);
    u16(summary, static_cast<std::uint16_t>(schemas_.size()));
    u32(summary, static_cast<std::uint32_t>(channels_.size()));
    u32(summary, 0);  // attachments
    u32(summary, 0);  // metadata
    u32(summary, static_cast<std::uint32_t>(chunk_indexes_.size()));
    u64(summary, start_time_);
    u64(summary, end_time_);
    const std::size_t mat = summary.size();
    u32(summary, 0);
    for (const auto& c : channels_) {
      u16(summary, c.id);
      u64(summary, c.count);
    }
    put32At(summary, mat, static_cast<std::uint32_t>(summary.size() - mat - 4));
    end(summary, at);
  });
  group(kChunkIndex, [&] {
    for (const auto& ci : chunk_indexes_) {
      const std::size_t at = begin(summary, kChunkIndex);
      u64(summary, ci.start_time);
      u64(summary, ci.end_time);
      u64(summary, ci.chunk_offset);
      u64(summary, ci.chunk_length);
      u32(summary, static_cast<std::uint32_t>(ci.message_index_offsets.size() * 10));
      for (const auto& [id, off] : ci.message_index_offsets) {
        u16(summary, id);
        u64(summary, off);
      }
      u64(summary, ci.message_index_length);
      str(summary, compressionName(compression_));
      u64(summary, ci.compressed_size);
      u64(summary, ci.uncompressed_size);
      end(summary, at);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& g : groups) {
    const std::size_t at = begin(summary, kSummaryOffset);
    u8(summary, g.op);
    u64(summary, g.start);
    u64(summary, g.length);
    end(summary, at);
  }
  // Footer; its CRC covers the summary up to and including summary_offset_start.
  u8(summary, kFooter);
  u64(summary, 8 + 8 + 4);  // the length first: the CRC covers it
  u64(summary, summary_start);
  u64(summary, summary_offset_start);
  const std::uint32_t crc = crc32(0, summary.data(), summary.size());
  u32(summary, crc);
  bytes(summary, kMagic, sizeof kMagic);
  out(summary);
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  flushChunk();
  writeSummary();
  const bool ok = std::fflush(file_) == 0;
  const bool closed_ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed_ok)
    throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
}

}  // namespace tauguard::record
