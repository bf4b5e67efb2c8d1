#include "mcap_stats.hpp"

#include <zstd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

#include "apps/record/mcap_reader.hpp"

namespace tauguard::record {
namespace {

constexpr std::size_t kMessageRecordHeader = 1 + 8 + 2 + 4 + 8 + 8;  // opcode, length, fields

double threadCpuSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Appends a Message record as McapWriter writes it (little-endian fields).
void appendRecord(std::vector<std::uint8_t>& b, const McapMessage& m) {
  auto put = [&b](std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  b.push_back(0x05);
  put(2 + 4 + 8 + 8 + m.size, 8);
  put(m.channel->id, 2);
  put(m.sequence, 4);
  put(m.log_time, 8);
  put(m.publish_time, 8);
  b.insert(b.end(), m.data, m.data + m.size);
}

/// Compresses records chunk by chunk (a chunk closes once it holds chunk_size bytes).
class ChunkCompressor {
 public:
  ChunkCompressor(int level, std::size_t chunk_size)
      : ctx_(ZSTD_createCCtx(), &ZSTD_freeCCtx), level_(level), chunk_size_(chunk_size) {
    if (!ctx_) throw std::runtime_error("cannot create a zstd context");
  }
  void add(const McapMessage& m) {
    appendRecord(chunk_, m);
    if (chunk_.size() >= chunk_size_) flush();
  }
  void flush() {
    if (chunk_.empty()) return;
    out_.resize(ZSTD_compressBound(chunk_.size()));
    const double t0 = threadCpuSeconds();
    const std::size_t n =
        ZSTD_compressCCtx(ctx_.get(), out_.data(), out_.size(), chunk_.data(), chunk_.size(), level_);
    cpu_s += threadCpuSeconds() - t0;
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    input += chunk_.size();
    output += n;
    chunk_.clear();
  }
  std::uint64_t input = 0, output = 0;
  double cpu_s = 0;

 private:
  std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)> ctx_;
  int level_;
  std::size_t chunk_size_;
  std::vector<std::uint8_t> chunk_, out_;
};

}  // namespace

double RecordingSize::projectedMegabytesPerMinute(const CompressionTrial& t) const {
  if (reference.ratio() <= 0) return 0;
  return megabytesPerMinute() * t.ratio() / reference.ratio();
}

RecordingSize analyseRecording(const std::string& path, int level, std::size_t chunk_size,
                               const std::vector<int>& levels,
                               const std::vector<std::size_t>& chunk_sizes,
                               std::uint64_t trial_bytes) {
  RecordingSize r;
  r.path = path;
  std::error_code ec;
  r.file_bytes = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(path + ": " + ec.message());
  std::map<std::string, TopicSize> topics;
  std::map<std::string, std::unique_ptr<ChunkCompressor>> per_topic;
  std::vector<std::unique_ptr<ChunkCompressor>> trials;
  ChunkCompressor reference(level, chunk_size);
  for (const int l : levels)
    for (const std::size_t c : chunk_sizes) {
      trials.push_back(std::make_unique<ChunkCompressor>(l, c));
      CompressionTrial t;
      t.level = l;
      t.chunk_size = c;
      r.trials.push_back(t);
    }
  // First pass: the record bytes, for the trials' windows.
  std::uint64_t total = 0;
  readMcap(path, [&](const McapMessage& m) {
    total += kMessageRecordHeader + m.size;
    return true;
  });
  constexpr std::uint64_t kWindow = 16u << 20;
  const std::uint64_t stride =
      trial_bytes == 0 ? 1 : std::max<std::uint64_t>(1, total / std::max<std::uint64_t>(trial_bytes, 1));
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> spans;  // topic -> first, last
  std::uint64_t at = 0;
  readMcap(path, [&](const McapMessage& m) {
    ++r.messages;
    r.record_bytes += kMessageRecordHeader + m.size;
    auto& span = spans[m.channel->topic];
    if (span.first == 0 || m.log_time < span.first) span.first = m.log_time;
    span.second = std::max(span.second, m.log_time);
    TopicSize& t = topics[m.channel->topic];
    t.topic = m.channel->topic;
    ++t.messages;
    t.message_bytes += m.size;
    t.record_bytes += kMessageRecordHeader + m.size;
    auto& pc = per_topic[m.channel->topic];
    if (!pc) pc = std::make_unique<ChunkCompressor>(level, chunk_size);
    pc->add(m);
    if ((at / kWindow) % stride == 0) {
      for (auto& c : trials) c->add(m);
      reference.add(m);
    }
    at += kMessageRecordHeader + m.size;
    return true;
  });
  std::uint64_t busiest = 0;
  for (const auto& [name, t] : topics)
    if (t.messages > busiest) {
      busiest = t.messages;
      r.duration_s = static_cast<double>(spans[name].second - spans[name].first) * 1e-9;
    }
  for (auto& [name, pc] : per_topic) {
    pc->flush();
    topics[name].compressed_bytes = pc->output;
  }
  reference.flush();
  r.reference.level = level;
  r.reference.chunk_size = chunk_size;
  r.reference.input_bytes = reference.input;
  r.reference.output_bytes = reference.output;
  r.reference.cpu_s = reference.cpu_s;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    trials[i]->flush();
    r.trials[i].input_bytes = trials[i]->input;
    r.trials[i].output_bytes = trials[i]->output;
    r.trials[i].cpu_s = trials[i]->cpu_s;
  }
  for (auto& [name, t] : topics) r.topics.push_back(t);
  std::sort(r.topics.begin(), r.topics.end(), [](const TopicSize& a, const TopicSize& b) {
    return a.compressed_bytes > b.compressed_bytes;
  });
  return r;
}

}  // namespace tauguard::record
