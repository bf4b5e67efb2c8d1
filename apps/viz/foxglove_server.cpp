// websocketpp on standalone asio (Debian's libasio-dev): defined before its headers.
#define ASIO_STANDALONE
#define _WEBSOCKETPP_CPP11_STL_
#include "foxglove_server.hpp"

#include "apps/record/rate_cap.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unordered_map>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace tauguard::viz {

namespace fs = std::filesystem;
using Server = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using json = nlohmann::json;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";

namespace {

std::uint64_t steadyNs() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

std::string contentType(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".urdf" || ext == ".xml") return "application/xml";
  return "application/octet-stream";
}

}  // namespace

struct FoxgloveServer::Impl {
  struct Subscription {
    std::uint32_t id;
    std::uint32_t channel;
    record::RateCap cap;  ///< the channel's max_rate_hz, on the steady clock
    std::uint64_t sent = 0, decimated = 0, dropped = 0, bytes = 0;
    std::uint64_t prefiltered_at_start = 0;  ///< the channel's prefiltered count at subscribe
  };
  struct Client {
    std::uint64_t id = 0;
    std::string address;
    std::chrono::steady_clock::time_point since;
    std::map<std::uint32_t, Subscription> subscriptions;  // by subscription id
  };

  ServerOptions options;
  Server server;
  std::vector<ChannelSpec> channels;
  std::vector<std::atomic<int>> subscribers;  // per channel, clients subscribed
  /// Per channel: the earliest slot of its rate-capped subscriptions (0: some subscription
  /// takes every message, or has no slot yet). publish() copies nothing before it.
  std::vector<std::atomic<std::uint64_t>> next_due_min;
  /// Per channel: messages publish() skipped before its next_due_min (decimated for every
  /// subscription of the channel).
  std::vector<std::atomic<std::uint64_t>> prefiltered;
  std::map<Hdl, Client, std::owner_less<Hdl>> clients;
  std::map<std::string, std::pair<std::string, std::string>> files;  // path -> content, type
  std::mutex files_mutex;
  std::thread thread;
  std::atomic<std::uint64_t> n_clients{0}, sent{0}, dropped_rate{0}, dropped_backpressure{0};
  std::string session_id;
  std::unique_ptr<asio::steady_timer> snapshot_timer;
  mutable std::mutex snapshot_mutex;
  std::vector<ClientStats> snapshot;  // guarded by snapshot_mutex

  explicit Impl(ServerOptions o) : options(std::move(o)), subscribers(0) {
    std::random_device rd;
    session_id = std::to_string(rd()) + std::to_string(rd());
  }

  void sendText(Hdl hdl, const json& j) {
    websocketpp::lib::error_code ec;
    server.send(hdl, j.dump(), websocketpp::frame::opcode::text, ec);
  }
  void status(Hdl hdl, int level, const std::string& message) {
    sendText(hdl, {{"op", "status"}, {"level", level}, {"message", message}});
  }

  json advertisement() const {
    json list = json::array();
    for (std::size_t i = 0; i < channels.size(); ++i) {
      const auto& c = channels[i];
      list.push_back({{"id", i},
                      {"topic", c.topic},
                      {"encoding", c.encoding},
                      {"schemaName", c.schema_name},
                      {"schema", c.schema},
                      {"schemaEncoding", c.schema_encoding}});
    }
    return {{"op", "advertise"}, {"channels", list}};
  }

  void onOpen(Hdl hdl) {
    Client c;
    c.id = ++n_clients;
    c.since = std::chrono::steady_clock::now();
    websocketpp::lib::error_code ec;
    if (auto con = server.get_con_from_hdl(hdl, ec); !ec) c.address = con->get_remote_endpoint();
    const std::uint64_t id = c.id;
    const std::string address = c.address;
    clients[hdl] = std::move(c);
    sendText(hdl, {{"op", "serverInfo"},
                   {"name", options.name},
                   {"capabilities", json::array()},
                   {"supportedEncodings", json::array()},
                   {"metadata", {{"client_id", std::to_string(id)}}},
                   {"sessionId", session_id}});
    sendText(hdl, advertisement());
    spdlog::info("viz: client {} connected from {} ({} now)", id, address, clients.size());
    takeSnapshot();
  }

  ClientStats statsOf(const Client& c, Hdl hdl) {
    ClientStats cs;
    cs.id = c.id;
    cs.address = c.address;
    cs.connected_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - c.since).count();
    websocketpp::lib::error_code ec;
    auto con = server.get_con_from_hdl(hdl, ec);
    if (!ec) cs.buffered = con->get_buffered_amount();
    for (const auto& [id, sub] : c.subscriptions) {
      SubscriptionStats s;
      s.topic = channels[sub.channel].topic;
      s.max_rate_hz = channels[sub.channel].max_rate_hz;
      s.sent = sub.sent;
      s.decimated = sub.decimated + (prefiltered[sub.channel].load() - sub.prefiltered_at_start);
      s.dropped = sub.dropped;
      s.bytes = sub.bytes;
      cs.subscriptions.push_back(std::move(s));
    }
    return cs;
  }

  /// One line: the client's counts per channel, as JSON (tests and scripts parse it).
  void logClient(const char* what, const Client& c, Hdl hdl) {
    const ClientStats cs = statsOf(c, hdl);
    json per = json::object();
    for (const auto& s : cs.subscriptions)
      per[s.topic] = {{"sent", s.sent},
                      {"decimated", s.decimated},
                      {"dropped", s.dropped},
                      {"bytes", s.bytes},
                      {"max_rate_hz", s.max_rate_hz}};
    spdlog::info("viz: client {} {} after {:.1f} s (per channel: sent, decimated by the rate cap, "
                 "dropped for a full send buffer): {}",
                 cs.id, what, cs.connected_s, per.dump());
  }

  void takeSnapshot() {
    std::vector<ClientStats> all;
    for (const auto& [hdl, c] : clients) all.push_back(statsOf(c, hdl));
    std::lock_guard<std::mutex> lock(snapshot_mutex);
    snapshot = std::move(all);
  }

  void scheduleSnapshot() {
    snapshot_timer->expires_after(std::chrono::seconds(1));
    snapshot_timer->async_wait([this](const asio::error_code& ec) {
      if (ec) return;
      takeSnapshot();
      scheduleSnapshot();
    });
  }

  /// The earliest slot of channel \p ch's subscriptions, for publish()'s prefilter.
  void updateNextDue(std::uint32_t ch) {
    std::uint64_t due = UINT64_MAX;
    bool any = false;
    for (const auto& [hdl, c] : clients)
      for (const auto& [id, sub] : c.subscriptions) {
        if (sub.channel != ch) continue;
        any = true;
        due = std::min(due, sub.cap.earliest());
      }
    next_due_min[ch] = any ? due : 0;
  }

  void onClose(Hdl hdl) {
    auto it = clients.find(hdl);
    if (it == clients.end()) return;
    logClient("left", it->second, hdl);
    std::set<std::uint32_t> chans;
    for (const auto& [id, s] : it->second.subscriptions) {
      --subscribers[s.channel];
      chans.insert(s.channel);
    }
    clients.erase(it);
    for (const auto ch : chans) updateNextDue(ch);
    spdlog::info("viz: {} client(s) now", clients.size());
    takeSnapshot();
  }

  void onMessage(Hdl hdl, Server::message_ptr msg) {
    auto it = clients.find(hdl);
    if (it == clients.end()) return;
    if (msg->get_opcode() != websocketpp::frame::opcode::text) {
      status(hdl, 2, "binary client messages are not supported (no clientPublish capability)");
      return;
    }
    json j;
    try {
      j = json::parse(msg->get_payload());
      const std::string op = j.at("op").get<std::string>();
      if (op == "subscribe") {
        for (const auto& s : j.at("subscriptions")) {
          const auto id = s.at("id").get<std::uint32_t>();
          const auto ch = s.at("channelId").get<std::uint32_t>();
          if (ch >= channels.size()) {
            status(hdl, 2, "subscribe: no channel " + std::to_string(ch));
            continue;
          }
          if (it->second.subscriptions.count(id)) {
            status(hdl, 2, "subscribe: subscription id " + std::to_string(id) + " in use");
            continue;
          }
          Subscription sub{id, ch, record::RateCap(channels[ch].max_rate_hz)};
          sub.prefiltered_at_start = prefiltered[ch].load();
          it->second.subscriptions[id] = sub;
          ++subscribers[ch];
          updateNextDue(ch);
        }
        takeSnapshot();
      } else if (op == "unsubscribe") {
        for (const auto& s : j.at("subscriptionIds")) {
          const auto id = s.get<std::uint32_t>();
          auto sub = it->second.subscriptions.find(id);
          if (sub == it->second.subscriptions.end()) continue;
          const std::uint32_t ch = sub->second.channel;
          --subscribers[ch];
          it->second.subscriptions.erase(sub);
          updateNextDue(ch);
        }
        takeSnapshot();
      } else {
        status(hdl, 1, "unsupported operation '" + op + "'");
      }
    } catch (const std::exception& e) {
      status(hdl, 2, std::string("malformed message: ") + e.what());
    }
  }

  void onHttp(Hdl hdl) {
    auto con = server.get_con_from_hdl(hdl);
    std::string path = con->get_resource();
    if (const auto q = path.find('?'); q != std::string::npos) path.resize(q);
    if (path == "/") path = "/index.html";
    {
      std::lock_guard<std::mutex> lock(files_mutex);
      if (auto f = files.find(path); f != files.end()) {
        con->set_status(websocketpp::http::status_code::ok);
        con->append_header("Content-Type", f->second.second);
        con->set_body(f->second.first);
        return;
      }
    }
    // Files of web/ (and its node_modules), never outside it.
    const bool safe = path.find("..") == std::string::npos && path.find("//") == std::string::npos;
    const fs::path file = fs::path(options.web_root) / path.substr(1);
    std::ifstream in(file, std::ios::binary);
    if (!safe || options.web_root.empty() || !fs::is_regular_file(file) || !in) {
      con->set_status(websocketpp::http::status_code::not_found);
      con->set_body("not found: " + path + "\n");
      return;
    }
    std::ostringstream body;
    body << in.rdbuf();
    con->set_status(websocketpp::http::status_code::ok);
    con->append_header("Content-Type", contentType(path));
    con->append_header("Cache-Control", "no-cache");
    con->set_body(body.str());
  }

  bool onValidate(Hdl hdl) {
    auto con = server.get_con_from_hdl(hdl);
    for (const auto& p : con->get_requested_subprotocols())
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    spdlog::warn("viz: refused a WebSocket client without the {} subprotocol", kSubprotocol);
    return false;
  }

  /// On the I/O thread: one Message Data frame to every subscription whose slot is due at
  /// \p t_ns (the schedule time publish() took) and whose client is under the send-buffer
  /// bound.
  void deliver(std::uint32_t channel, std::uint64_t t_ns, std::uint64_t time_ns,
               const std::string& payload) {
    const bool capped = channels[channel].max_rate_hz > 0;
    std::string frame;
    for (auto& [hdl, client] : clients) {
      for (auto& [id, sub] : client.subscriptions) {
        if (sub.channel != channel) continue;
        if (!sub.cap.take(t_ns)) {
          ++sub.decimated;
          ++dropped_rate;
          continue;
        }
        websocketpp::lib::error_code ec;
        auto con = server.get_con_from_hdl(hdl, ec);
        if (ec) continue;
        if (con->get_buffered_amount() > options.max_buffered_bytes) {
          ++sub.dropped;
          ++dropped_backpressure;
          continue;
        }
        frame.resize(13);
        frame[0] = 0x01;
        for (int i = 0; i < 4; ++i) frame[1 + i] = static_cast<char>((id >> (8 * i)) & 0xFF);
        for (int i = 0; i < 8; ++i) frame[5 + i] = static_cast<char>((time_ns >> (8 * i)) & 0xFF);
        frame.append(payload);
        con->send(frame, websocketpp::frame::opcode::binary);
        ++sub.sent;
        sub.bytes += frame.size();
        ++sent;
      }
    }
    if (capped) updateNextDue(channel);
  }
};

FoxgloveServer::FoxgloveServer(ServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}

FoxgloveServer::~FoxgloveServer() {
  if (impl_->thread.joinable()) {
    asio::post(impl_->server.get_io_service(), [this] {
      websocketpp::lib::error_code ec;
      impl_->server.stop_listening(ec);
      if (impl_->snapshot_timer) impl_->snapshot_timer->cancel();
      for (auto& [hdl, c] : impl_->clients) {
        impl_->logClient("still connected at the stop", c, hdl);
        impl_->server.close(hdl, websocketpp::close::status::going_away, "server stops", ec);
      }
    });
    // Give the close frames a moment, then stop the loop.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    impl_->server.stop();
    impl_->thread.join();
  }
}

std::uint32_t FoxgloveServer::addChannel(const ChannelSpec& spec) {
  if (impl_->thread.joinable()) throw std::logic_error("addChannel after start");
  impl_->channels.push_back(spec);
  return static_cast<std::uint32_t>(impl_->channels.size() - 1);
}

void FoxgloveServer::addFile(const std::string& path, const std::string& content,
                             const std::string& content_type) {
  std::lock_guard<std::mutex> lock(impl_->files_mutex);
  impl_->files[path] = {content, content_type};
}

void FoxgloveServer::start() {
  Impl& s = *impl_;
  s.subscribers = std::vector<std::atomic<int>>(s.channels.size());
  s.next_due_min = std::vector<std::atomic<std::uint64_t>>(s.channels.size());
  s.prefiltered = std::vector<std::atomic<std::uint64_t>>(s.channels.size());
  s.server.clear_access_channels(websocketpp::log::alevel::all);
  s.server.clear_error_channels(websocketpp::log::elevel::all);
  s.server.init_asio();
  s.server.set_reuse_addr(true);
  s.server.set_open_handler([&s](Hdl h) { s.onOpen(h); });
  s.server.set_close_handler([&s](Hdl h) { s.onClose(h); });
  s.server.set_fail_handler([](Hdl) {});
  s.server.set_message_handler([&s](Hdl h, Server::message_ptr m) { s.onMessage(h, m); });
  s.server.set_http_handler([&s](Hdl h) { s.onHttp(h); });
  s.server.set_validate_handler([&s](Hdl h) { return s.onValidate(h); });
  websocketpp::lib::error_code ec;
  const auto address = asio::ip::make_address(s.options.bind, ec);
  if (ec) throw std::runtime_error("--bind " + s.options.bind + ": " + ec.message());
  s.server.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(s.options.port)),
                  ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + s.options.bind + ":" +
                             std::to_string(s.options.port) + ": " + ec.message());
  asio::error_code aec;
  const auto local = s.server.get_local_endpoint(aec);
  if (aec) throw std::runtime_error("local endpoint: " + aec.message());
  port_ = local.port();
  s.server.start_accept(ec);
  if (ec) throw std::runtime_error("accept: " + ec.message());
  s.snapshot_timer = std::make_unique<asio::steady_timer>(s.server.get_io_service());
  s.scheduleSnapshot();
  s.thread = std::thread([&s] { s.server.run(); });
}

bool FoxgloveServer::subscribed(std::uint32_t channel) const {
  return channel < impl_->subscribers.size() && impl_->subscribers[channel].load() > 0;
}

void FoxgloveServer::publish(std::uint32_t channel, std::uint64_t time_ns, const std::uint8_t* data,
                             std::size_t size, std::uint64_t schedule_ns) {
  if (!subscribed(channel)) return;
  const std::uint64_t t = schedule_ns ? schedule_ns : steadyNs();
  // No subscription's slot is due: decimated for all of them, not even copied.
  if (t < impl_->next_due_min[channel].load(std::memory_order_relaxed)) {
    ++impl_->prefiltered[channel];
    ++impl_->dropped_rate;
    return;
  }
  auto payload = std::make_shared<std::string>(reinterpret_cast<const char*>(data), size);
  asio::post(impl_->server.get_io_service(), [this, channel, t, time_ns, payload] {
    impl_->deliver(channel, t, time_ns, *payload);
  });
}

ServerStats FoxgloveServer::stats() const {
  return {impl_->n_clients.load(), impl_->sent.load(), impl_->dropped_rate.load(),
          impl_->dropped_backpressure.load()};
}

std::vector<ClientStats> FoxgloveServer::clientStats() const {
  std::lock_guard<std::mutex> lock(impl_->snapshot_mutex);
  return impl_->snapshot;
}

}  // namespace tauguard::viz
