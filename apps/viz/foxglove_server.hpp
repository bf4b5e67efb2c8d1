#pragma once
/// \file
/// A Foxglove WebSocket protocol server (foxglove.websocket.v1, github.com/foxglove/ws-protocol)
/// on websocketpp (Debian's libwebsocketpp-dev, standalone asio), which also serves the built-in
/// page over plain HTTP on the same port.
///
/// Protocol subset: serverInfo and advertise on connect, subscribe / unsubscribe from clients,
/// binary Message Data frames (opcode 0x01, uint32 subscription id, uint64 timestamp [ns], the
/// payload), status messages for client errors.
///
/// Two bounds keep a slow viewer from costing anything but its own frames:
///  - a rate cap per channel and per client: a client's subscription gets at most max_rate_hz
///    messages a second, on a fixed schedule (a message is sent when its schedule time (its
///    source time, or when publish() was called) reached
///    the subscription's next slot, up to a quarter period early; the slot then moves on by
///    1 / rate, so the mean never exceeds the cap): the messages between slots are *decimated*
///    for that client. 0: every message. A message no subscription's slot
///    is due for is not even copied to the I/O thread.
///  - the send buffer as the last resort: a client whose buffer holds more than
///    max_buffered_bytes gets nothing until it drains; a message its slot was due for is then
///    *dropped* (and the slot moves on, so a stalled client costs one attempt a slot, not one a
///    message).
/// Each client's per-channel counts (sent, decimated, dropped, bytes) are logged when it leaves
/// and available as clientStats(); the client learns its own id from serverInfo's metadata
/// ("client_id").
/// All connection state lives on the server's one I/O thread; publish() only posts to it.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace tauguard::viz {

struct ChannelSpec {
  std::string topic;
  std::string encoding;         ///< "cdr", "json"
  std::string schema_name;      ///< e.g. "tauguard::msg::JointState", "foxglove.SceneUpdate"
  std::string schema;           ///< the IDL text, the JSON schema
  std::string schema_encoding;  ///< "omgidl", "jsonschema"
  double max_rate_hz = 0;       ///< per client and subscription; 0: every message
};

struct ServerOptions {
  std::string bind = "127.0.0.1";  ///< loopback by default; "0.0.0.0" to serve other hosts
  int port = 8765;                 ///< 0: an ephemeral port (see FoxgloveServer::port())
  std::string web_root;            ///< the web/ folder: index.html, *.js, node_modules/
  std::size_t max_buffered_bytes = 4u << 20;
  std::string name = "tauguard";
};

/// Totals over every client since start.
struct ServerStats {
  std::uint64_t clients = 0;               ///< clients that connected
  std::uint64_t sent = 0;                  ///< Message Data frames sent
  std::uint64_t dropped_rate = 0;          ///< decimated by the rate caps
  std::uint64_t dropped_backpressure = 0;  ///< dropped for clients over the send-buffer bound
};

/// One client's subscription of one channel.
struct SubscriptionStats {
  std::string topic;
  double max_rate_hz = 0;
  std::uint64_t sent = 0, decimated = 0, dropped = 0, bytes = 0;
};

/// One connected client (or one that just left).
struct ClientStats {
  std::uint64_t id = 0;      ///< as in serverInfo's metadata client_id and the log
  std::string address;       ///< remote endpoint
  double connected_s = 0;    ///< seconds since it connected
  std::size_t buffered = 0;  ///< bytes in its send buffer now
  std::vector<SubscriptionStats> subscriptions;
};

class FoxgloveServer {
 public:
  explicit FoxgloveServer(ServerOptions options);
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// Adds a channel (before start()); returns its id.
  std::uint32_t addChannel(const ChannelSpec& spec);
  /// Serves \p content at the HTTP path \p path (e.g. "/robot.urdf").
  void addFile(const std::string& path, const std::string& content,
               const std::string& content_type);
  /// Listens and starts the I/O thread. \throws std::runtime_error if it cannot listen.
  void start();
  /// The port listened on (after start()).
  int port() const { return port_.load(); }
  /// Whether any client subscribes to \p channel (so derived data need not be computed).
  bool subscribed(std::uint32_t channel) const;
  /// Sends \p data to every client subscribed to \p channel (subject to the rate caps and the
  /// client's back-pressure), stamped \p time_ns. The rate caps schedule on \p schedule_ns (a
  /// sample's source time; 0: the steady clock now). Thread-safe.
  void publish(std::uint32_t channel, std::uint64_t time_ns, const std::uint8_t* data,
               std::size_t size, std::uint64_t schedule_ns = 0);
  void publish(std::uint32_t channel, std::uint64_t time_ns, const std::string& data) {
    publish(channel, time_ns, reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
  }
  ServerStats stats() const;
  /// The connected clients' counts, as of the I/O thread's last snapshot (once a second, and
  /// when a client connects or leaves). Thread-safe.
  std::vector<ClientStats> clientStats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  std::atomic<int> port_{0};
};

}  // namespace tauguard::viz
