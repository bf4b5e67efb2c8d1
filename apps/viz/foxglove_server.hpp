#pragma once
/// \file
/// A Foxglove WebSocket protocol server (foxglove.websocket.v1, github.com/foxglove/ws-protocol)
/// on websocketpp (Debian's libwebsocketpp-dev, standalone asio), which also serves the built-in
/// page over plain HTTP on the same port.
///
/// Protocol subset: serverInfo and advertise on connect, subscribe / unsubscribe from clients,
/// binary Message Data frames (opcode 0x01, uint32 subscription id, uint64 timestamp [ns], the
/// payload), status messages for client errors. Every channel has an optional rate bound: a
/// client's subscription gets at most max_rate_hz messages a second (the newer ones in between
/// are dropped, per client). A client whose send buffer holds more than max_buffered_bytes gets
/// nothing more until it drains: a slow viewer costs dropped frames, never a blocked publisher.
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
  double max_rate_hz = 0;       ///< per client; 0: every message
};

struct ServerOptions {
  std::string bind = "127.0.0.1";  ///< loopback by default; "0.0.0.0" to serve other hosts
  int port = 8765;                 ///< 0: an ephemeral port (see FoxgloveServer::port())
  std::string web_root;            ///< the web/ folder: index.html, *.js, node_modules/
  std::size_t max_buffered_bytes = 4u << 20;
  std::string name = "tauguard";
};

struct ServerStats {
  std::uint64_t clients = 0, sent = 0, dropped_rate = 0, dropped_backpressure = 0;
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
  /// Sends \p data to every client subscribed to \p channel (subject to the rate bound and the
  /// client's back-pressure). Thread-safe.
  void publish(std::uint32_t channel, std::uint64_t time_ns, const std::uint8_t* data,
               std::size_t size);
  void publish(std::uint32_t channel, std::uint64_t time_ns, const std::string& data) {
    publish(channel, time_ns, reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
  }
  ServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  std::atomic<int> port_{0};
};

}  // namespace tauguard::viz
