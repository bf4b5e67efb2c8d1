#include "mcap_recorder.hpp"

#include <chrono>
#include <map>
#include <stdexcept>

namespace tauguard::record {

McapRecorder::McapRecorder(dds::Participant& participant, const std::string& path,
                           Compression compression, const std::vector<TopicInfo>& topics,
                           std::size_t chunk_size, int zstd_level,
                           const std::map<std::string, double>& max_rate_hz) {
  writer_ = std::make_unique<McapWriter>(path, compression, chunk_size, zstd_level);
  std::map<std::string, std::uint16_t> schemas;
  for (const auto& t : topics) {
    auto it = schemas.find(t.type);
    if (it == schemas.end())
      it = schemas.emplace(t.type, writer_->addSchema(t.type, "omgidl", idlText())).first;
    channels_.push_back(writer_->addChannel(it->second, t.topic, "cdr"));
    const auto r = max_rate_hz.find(t.topic);
    caps_.emplace_back(r == max_rate_hz.end() ? 0.0 : r->second);
  }
  for (const auto& [topic, rate] : max_rate_hz) {
    bool found = false;
    for (const auto& t : topics) found = found || t.topic == topic;
    if (!found) throw std::invalid_argument("--max-rate names '" + topic + "', not a recorded topic");
  }
  decimated_.assign(topics.size(), 0);
  tap_ = std::make_unique<TopicTap>(
      participant, topics,
      [this](std::size_t topic, std::uint64_t log_ns, std::uint64_t publish_ns,
             const std::uint8_t* cdr, std::size_t size) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!writer_ || !error_.empty()) return;
        // On the writer's source time: a backlog worked off after a stall is thinned as the
        // stream was (the viewer's rule).
        if (caps_[topic].capped() && !caps_[topic].take(publish_ns)) {
          ++decimated_[topic];
          return;
        }
        try {
          writer_->write(channels_[topic], log_ns, publish_ns, cdr, size);
        } catch (const std::exception& e) {
          error_ = e.what();
        }
      });
}

McapRecorder::~McapRecorder() {
  try {
    close();
  } catch (const std::exception&) {
    // Reported by an explicit close().
  }
}

void McapRecorder::close() {
  tap_.reset();  // joins the tap's thread: nothing is written after this
  std::lock_guard<std::mutex> lock(mutex_);
  if (!writer_) return;
  auto w = std::move(writer_);
  if (!error_.empty()) throw std::runtime_error(error_);
  w->close();
}

int McapRecorder::matched(const std::string& topic) const {
  if (!tap_) return 0;
  for (std::size_t i = 0; i < tap_->topics().size(); ++i)
    if (tap_->topics()[i].topic == topic) return tap_->matched(i);
  return 0;
}

std::uint64_t McapRecorder::messages() {
  std::lock_guard<std::mutex> lock(mutex_);
  return writer_ ? writer_->messageCount() : 0;
}

std::uint64_t McapRecorder::decimated(std::size_t i) {
  std::lock_guard<std::mutex> lock(mutex_);
  return i < decimated_.size() ? decimated_[i] : 0;
}

std::uint64_t McapRecorder::bytes() {
  std::lock_guard<std::mutex> lock(mutex_);
  return writer_ ? writer_->bytesWritten() : 0;
}

}  // namespace tauguard::record
