#include "mcap_reader.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "apps/record/mcap_writer.hpp"

namespace tauguard::record {
namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

/// A bounds-checked little-endian cursor over one record's content.
struct Cursor {
  const std::uint8_t* p;
  std::size_t n, at = 0;
  const std::string& where;
  void need(std::size_t k) const {
    if (n - at < k) throw std::runtime_error(where + ": record truncated");
  }
  template <typename T>
  T get() {
    need(sizeof(T));
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v |= static_cast<T>(static_cast<T>(p[at + i]) << (8 * i));
    at += sizeof(T);
    return v;
  }
  std::string str() {
    const auto len = get<std::uint32_t>();
    need(len);
    std::string s(reinterpret_cast<const char*>(p + at), len);
    at += len;
    return s;
  }
};

struct State {
  std::string path;
  std::map<std::uint16_t, std::pair<std::string, std::string>> schemas;  // name, encoding
  std::map<std::uint16_t, McapChannel> channels;
  std::vector<std::uint8_t> chunk;
};

/// Handles one record; false when the reader must stop (DataEnd, or the callback said so).
bool record(State& s, std::uint8_t op, const std::uint8_t* p, std::size_t n,
            const std::string& where, const std::function<bool(const McapMessage&)>& cb) {
  Cursor c{p, n, 0, where};
  switch (op) {
    case 0x03: {  // Schema
      const auto id = c.get<std::uint16_t>();
      std::string name = c.str();
      std::string enc = c.str();
      s.schemas[id] = {name, enc};
      return true;
    }
    case 0x04: {  // Channel
      McapChannel ch;
      ch.id = c.get<std::uint16_t>();
      ch.schema_id = c.get<std::uint16_t>();
      ch.topic = c.str();
      ch.message_encoding = c.str();
      if (auto it = s.schemas.find(ch.schema_id); it != s.schemas.end()) {
        ch.schema_name = it->second.first;
        ch.schema_encoding = it->second.second;
      }
      s.channels[ch.id] = ch;
      return true;
    }
    case 0x05: {  // Message
      McapMessage m;
      const auto id = c.get<std::uint16_t>();
      const auto it = s.channels.find(id);
      if (it == s.channels.end())
        throw std::runtime_error(where + ": message on channel " + std::to_string(id) +
                                 " before its Channel record");
      m.channel = &it->second;
      m.sequence = c.get<std::uint32_t>();
      m.log_time = c.get<std::uint64_t>();
      m.publish_time = c.get<std::uint64_t>();
      m.data = p + c.at;
      m.size = n - c.at;
      return cb(m);
    }
    case 0x06: {  // Chunk
      c.get<std::uint64_t>();
      c.get<std::uint64_t>();
      const auto uncompressed = c.get<std::uint64_t>();
      const auto crc = c.get<std::uint32_t>();
      const std::string compression = c.str();
      const auto size = c.get<std::uint64_t>();
      c.need(size);
      const std::uint8_t* data = p + c.at;
      s.chunk.resize(uncompressed);
      if (compression.empty()) {
        if (size != uncompressed) throw std::runtime_error(where + ": chunk sizes disagree");
        std::memcpy(s.chunk.data(), data, size);
      } else if (compression == "zstd") {
        const std::size_t got = ZSTD_decompress(s.chunk.data(), uncompressed, data, size);
        if (ZSTD_isError(got) || got != uncompressed)
          throw std::runtime_error(where + ": zstd chunk does not decompress to its size");
      } else if (compression == "lz4") {
        LZ4F_dctx* ctx = nullptr;
        if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
          throw std::runtime_error(where + ": lz4 context");
        std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> guard(
            ctx, LZ4F_freeDecompressionContext);
        std::size_t out_size = uncompressed, in_size = size;
        const std::size_t r =
            LZ4F_decompress(ctx, s.chunk.data(), &out_size, data, &in_size, nullptr);
        if (LZ4F_isError(r) || out_size != uncompressed)
          throw std::runtime_error(where + ": lz4 chunk does not decompress to its size");
      } else {
        throw std::runtime_error(where + ": chunk compression '" + compression + "' unsupported");
      }
      if (crc != 0 && crc32(0, s.chunk.data(), s.chunk.size()) != crc)
        throw std::runtime_error(where + ": chunk CRC mismatch");
      const std::vector<std::uint8_t> records = std::move(s.chunk);
      std::size_t at = 0;
      while (at < records.size()) {
        if (records.size() - at < 9) throw std::runtime_error(where + ": chunk record truncated");
        const std::uint8_t iop = records[at];
        std::uint64_t len = 0;
        for (int i = 0; i < 8; ++i)
          len |= static_cast<std::uint64_t>(records[at + 1 + i]) << (8 * i);
        if (records.size() - at - 9 < len)
          throw std::runtime_error(where + ": chunk record truncated");
        if (!record(s, iop, records.data() + at + 9, len, where, cb)) return false;
        at += 9 + len;
      }
      return true;
    }
    case 0x0F:  // DataEnd: the summary follows
      return false;
    default:  // Header, MessageIndex, Attachment, Metadata, ...: not needed to replay
      return true;
  }
}

}  // namespace

void readMcap(const std::string& path, const std::function<bool(const McapMessage&)>& on_message) {
  std::unique_ptr<std::FILE, decltype(&std::fclose)> f(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!f) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::uint8_t magic[8];
  if (std::fread(magic, 1, 8, f.get()) != 8 || std::memcmp(magic, kMagic, 8) != 0)
    throw std::runtime_error(path + ": offset 0: not an MCAP file (magic)");
  State s;
  s.path = path;
  std::vector<std::uint8_t> content;
  std::uint64_t offset = 8;
  for (;;) {
    std::uint8_t head[9];
    const std::size_t got = std::fread(head, 1, 9, f.get());
    if (got == 0)
      throw std::runtime_error(path + ": offset " + std::to_string(offset) +
                               ": ends before DataEnd (an unfinished recording)");
    if (got != 9)
      throw std::runtime_error(path + ": offset " + std::to_string(offset) +
                               ": record header truncated");
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(head[1 + i]) << (8 * i);
    if (len > (1ull << 32))
      throw std::runtime_error(path + ": offset " + std::to_string(offset) + ": record length " +
                               std::to_string(len) + " implausible");
    content.resize(len);
    if (std::fread(content.data(), 1, len, f.get()) != len)
      throw std::runtime_error(path + ": offset " + std::to_string(offset) + ": record truncated");
    const std::string where = path + ": offset " + std::to_string(offset);
    if (!record(s, head[0], content.data(), len, where, on_message)) return;
    offset += 9 + len;
  }
}

}  // namespace tauguard::record
