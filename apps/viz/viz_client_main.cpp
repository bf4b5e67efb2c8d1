// tauguard_viz_client: a headless Foxglove WebSocket client of tauguard_viz (docs/viz.md): it
// connects (retrying until the server listens), subscribes to every advertised channel (or
// those of --topics) and reads every frame as fast as it comes, counting frames and bytes per
// channel; prints them when it stops (SIGINT/SIGTERM, --duration). `tauguard bench latency
// --compare-viz` uses it as the connected viewer.
#define ASIO_STANDALONE
#define _WEBSOCKETPP_CPP11_STL_
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <websocketpp/client.hpp>

#include "apps/record/background.hpp"
#include "services/common/cli_args.hpp"
#include "services/node/cpu_affinity.hpp"
#include <websocketpp/config/asio_no_tls_client.hpp>

namespace {

using Client = websocketpp::client<websocketpp::config::asio_client>;
using json = nlohmann::json;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

constexpr const char* kUsage =
    "usage: tauguard_viz_client [--host H] [--port N] [--topics a,b,...] [--duration S] "
    "[--connect-timeout S] [--nice N | --idle] [--cpus LIST]\n";

struct Counts {
  std::string topic;
  std::uint64_t frames = 0, bytes = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string host = "127.0.0.1", topics_arg;
  int port = 8765;
  double duration = -1, connect_timeout = 60;
  int nice = 0;
  bool idle = false;
  std::vector<int> cpus;  // --cpus: the CPU plan of bench latency (apps/launch/cpu_plan.hpp)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "tauguard_viz_client: " << a << " needs a value\n" << kUsage;
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage
                << "A headless client of tauguard_viz (foxglove.websocket.v1): subscribes to "
                   "every channel (or\n"
                   "--topics), reads every frame, prints the frames and bytes per channel when it "
                   "stops.\n"
                   "  --host H             server (default 127.0.0.1)\n"
                   "  --port N             port (default 8765)\n"
                   "  --topics a,b         only these channels\n"
                   "  --duration S         stop after S seconds (default: SIGINT/SIGTERM)\n"
                   "  --connect-timeout S  retry connecting this long (default 60)\n"
                   "  --nice N             run at nice N (default 0)\n"
                   "  --idle               run as SCHED_IDLE\n"
                   "  --cpus LIST          run only on these CPUs, e.g. 0 or 0,1\n";
      return 0;
    } else if (a == "--host") {
      host = value();
    } else if (a == "--port") {
      port = std::atoi(value().c_str());
    } else if (a == "--topics") {
      topics_arg = value();
    } else if (a == "--duration") {
      duration = std::atof(value().c_str());
    } else if (a == "--nice") {
      nice = std::atoi(value().c_str());
    } else if (a == "--idle") {
      idle = true;
    } else if (a == "--cpus") {
      try {
        cpus = tauguard::node::parseCpuList(value(), "--cpus");
      } catch (const std::invalid_argument& e) {
        std::cerr << "tauguard_viz_client: " << e.what() << "\n" << kUsage;
        return 2;
      }
    } else if (a == "--connect-timeout") {
      connect_timeout = std::atof(value().c_str());
    } else {
      std::cerr << "tauguard_viz_client: unknown option " << a << "\n" << kUsage;
      return 2;
    }
  }
  const std::vector<std::string> topic_list = tauguard::splitList(topics_arg);
  const std::set<std::string> wanted(topic_list.begin(), topic_list.end());
  if (!cpus.empty())
    if (const int err = tauguard::node::setCpuAffinity(cpus); err != 0) {
      std::cerr << "tauguard_viz_client: --cpus: sched_setaffinity failed: " << std::strerror(err)
                << "\n";
      return 1;
    }
  if (const std::string e = tauguard::record::runInBackground(nice, idle); !e.empty())
    std::cerr << "tauguard_viz_client: " << e << "\n";
  ::signal(SIGINT, onSignal);
  ::signal(SIGTERM, onSignal);

  Client client;
  client.clear_access_channels(websocketpp::log::alevel::all);
  client.clear_error_channels(websocketpp::log::elevel::all);
  client.init_asio();
  std::map<std::uint32_t, Counts> by_sub;  // subscription id -> counts (I/O thread only)
  std::atomic<bool> open{false}, failed{false};
  std::string client_id;
  client.set_open_handler([&](websocketpp::connection_hdl) { open = true; });
  client.set_fail_handler([&](websocketpp::connection_hdl) { failed = true; });
  client.set_close_handler([&](websocketpp::connection_hdl) { g_stop = true; });
  client.set_message_handler([&](websocketpp::connection_hdl hdl, Client::message_ptr msg) {
    if (msg->get_opcode() == websocketpp::frame::opcode::binary) {
      const std::string& p = msg->get_payload();
      if (p.size() < 13 || p[0] != 0x01) return;
      std::uint32_t id = 0;
      for (int i = 0; i < 4; ++i) id |= static_cast<std::uint32_t>(static_cast<unsigned char>(p[1 + i])) << (8 * i);
      auto it = by_sub.find(id);
      if (it == by_sub.end()) return;
      ++it->second.frames;
      it->second.bytes += p.size();
      return;
    }
    const json j = json::parse(msg->get_payload(), nullptr, false);
    if (j.is_discarded()) return;
    const std::string op = j.value("op", "");
    if (op == "serverInfo") {
      client_id = j.value("metadata", json::object()).value("client_id", "");
    } else if (op == "advertise") {
      json subs = json::array();
      for (const auto& c : j.at("channels")) {
        const std::string topic = c.value("topic", "");
        if (!wanted.empty() && !wanted.count(topic)) continue;
        const auto id = static_cast<std::uint32_t>(by_sub.size() + 1);
        by_sub[id] = Counts{topic};
        subs.push_back({{"id", id}, {"channelId", c.at("id")}});
      }
      websocketpp::lib::error_code ec;
      client.send(hdl, json{{"op", "subscribe"}, {"subscriptions", subs}}.dump(),
                  websocketpp::frame::opcode::text, ec);
    }
  });

  const std::string uri = "ws://" + host + ":" + std::to_string(port);
  const auto start = std::chrono::steady_clock::now();
  client.start_perpetual();
  std::thread io([&] { client.run(); });
  bool connecting = false, was_open = false;
  Client::connection_ptr con;
  int rc = 0;
  while (!g_stop) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (duration >= 0 && t >= duration) break;
    if (open && !was_open) {
      was_open = true;
      std::printf("viz_client: connected to %s\n", uri.c_str());
      std::fflush(stdout);
    }
    if (!open && (!connecting || failed)) {
      if (failed && t >= connect_timeout) {
        std::cerr << "tauguard_viz_client: could not connect to " << uri << " within "
                  << connect_timeout << " s\n";
        rc = 1;
        break;
      }
      if (failed) std::this_thread::sleep_for(std::chrono::milliseconds(200));
      websocketpp::lib::error_code ec;
      con = client.get_connection(uri, ec);
      if (ec) {
        std::cerr << "tauguard_viz_client: " << uri << ": " << ec.message() << "\n";
        rc = 2;
        break;
      }
      con->add_subprotocol("foxglove.websocket.v1");
      failed = false;
      connecting = true;
      client.connect(con);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  client.stop_perpetual();
  if (open) {
    websocketpp::lib::error_code ec;
    client.close(con->get_handle(), websocketpp::close::status::going_away, "client stops", ec);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  client.stop();
  io.join();
  std::uint64_t frames = 0, bytes = 0;
  for (const auto& [id, c] : by_sub) {
    frames += c.frames;
    bytes += c.bytes;
    std::printf("viz_client: %s: %llu frames, %llu bytes\n", c.topic.c_str(),
                static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.bytes));
  }
  std::printf("viz_client: client %s: %llu frames, %llu bytes on %zu channels\n",
              client_id.empty() ? "?" : client_id.c_str(), static_cast<unsigned long long>(frames),
              static_cast<unsigned long long>(bytes), by_sub.size());
  return rc;
}
