#pragma once
// Separate hosts on one machine: one Linux network namespace per process, each with a single
// veth link `tg0` into a Linux bridge that lives in a namespace of its own, so the test adds
// nothing to the root namespace (no interface, route or firewall rule) and nothing the
// processes send leaves the test's namespaces. Packet loss and outages are nftables rules in
// each namespace's own table (`tc netem` is not available on every kernel we run on).
//
// Names carry the test process's pid (`tgns-<pid>-<tag>-<host>`); the destructor kills what is
// still running inside and deletes every namespace, and the constructor first removes the
// leftovers of runs whose process is gone (a test killed by ctest's time-out).
#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace tauguard::test {

struct CommandResult {
  int rc = -1;
  std::string output;  ///< stdout and stderr
};

/// Runs \p cmd with /bin/sh (the tests build every command from fixed words and names).
inline CommandResult shell(const std::string& cmd) {
  CommandResult r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = ::pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return r;
}

/// The absolute path of a system tool (the harness starts executables without a PATH search).
inline std::string toolPath(const std::string& name) {
  for (const char* dir : {"/usr/sbin", "/sbin", "/usr/bin", "/bin"})
    if (::access((std::string(dir) + "/" + name).c_str(), X_OK) == 0)
      return std::string(dir) + "/" + name;
  return "";
}

class NetnsLab {
 public:
  static constexpr const char* kPrefix = "tgns-";
  static constexpr const char* kLink = "tg0";  ///< each host's interface

  /// One namespace per entry of \p hosts, addresses 10.<subnet>.0.<1..>/24, all on one bridge.
  NetnsLab(const std::string& tag, const std::vector<std::string>& hosts, int subnet)
      : ip_(toolPath("ip")), nft_(toolPath("nft")) {
    removeLeftovers();
    base_ = std::string(kPrefix) + std::to_string(::getpid()) + "-" + tag + "-";
    try {
      build(hosts, subnet);
    } catch (...) {
      teardown(namespaces_);  // the destructor does not run for a constructor that throws
      throw;
    }
  }
  ~NetnsLab() { teardown(namespaces_); }
  NetnsLab(const NetnsLab&) = delete;
  NetnsLab& operator=(const NetnsLab&) = delete;

  const std::string& ns(const std::string& host) const { return hosts_.at(host); }
  const std::string& address(const std::string& host) const { return addresses_.at(host); }
  /// The command prefix that starts a program in \p host's namespace.
  std::vector<std::string> exec(const std::string& host) const {
    return {ip_, "netns", "exec", ns(host)};
  }

  /// Drops \p percent % of the datagrams \p host receives (nftables numgen: independent per
  /// datagram). nft runs under SCHED_FIFO (best effort), so that the rule is in place when asked.
  void setLoss(const std::string& host, int percent) {
    nft(host, "flush chain inet tauguard_lab input", 10);
    if (percent > 0)
      nft(host,
          "add rule inet tauguard_lab input iifname " + std::string(kLink) +
              " numgen random mod 100 < " + std::to_string(percent) + " counter drop",
          10);
  }
  /// Datagrams \p host's loss rule dropped so far (its nftables counter).
  long dropped(const std::string& host) {
    CommandResult r;
    inNamespace(host, [&] { r = shell(nft_ + " list chain inet tauguard_lab input"); });
    const auto at = r.output.find("counter packets ");
    return at == std::string::npos ? 0 : std::strtol(r.output.c_str() + at + 16, nullptr, 10);
  }
  /// UDP datagrams \p host's kernel dropped because a socket's receive buffer was full (a
  /// process that did not read in time), from its /proc/net/snmp (RcvbufErrors).
  long udpReceiveBufferErrors(const std::string& host) {
    CommandResult r;
    inNamespace(host, [&] { r = shell("cat /proc/net/snmp"); });
    std::istringstream in(r.output);
    std::vector<std::string> names;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("Udp: ", 0) != 0) continue;
      std::istringstream words(line.substr(5));
      std::vector<std::string> w{std::istream_iterator<std::string>(words),
                                 std::istream_iterator<std::string>()};
      if (names.empty()) {
        names = w;
        continue;
      }
      for (std::size_t i = 0; i < names.size() && i < w.size(); ++i)
        if (names[i] == "RcvbufErrors") return std::strtol(w[i].c_str(), nullptr, 10);
    }
    return -1;
  }
  /// Every datagram \p host receives is dropped while on (one rule added to, then flushed from,
  /// the namespace's outage chain: one nft command each).
  /// nft runs under SCHED_FIFO, as for setLoss.
  void setOutage(const std::string& host, bool on) {
    if (on)
      nft(host, "add rule inet tauguard_lab outage iifname " + std::string(kLink) + " counter drop",
          10);
    else
      nft(host, "flush chain inet tauguard_lab outage", 10);
  }
  /// `nft 'ARGS'` in \p host's namespace (one nft command, no single quotes in it); throws on
  /// failure. Started from a thread in the namespace (not through `ip netns exec`, which also
  /// sets up a mount namespace): on a loaded machine that takes tens of ms less.
  void nft(const std::string& host, const std::string& args, int fifo_priority = 0) {
    CommandResult r;
    inNamespace(
        host, [&] { r = shell(nft_ + " '" + args + "'"); }, fifo_priority);
    if (r.rc != 0)
      throw std::runtime_error("nft " + args + " in " + ns(host) + ": exit " +
                               std::to_string(r.rc) + ": " + r.output);
  }

  /// Runs \p fn on a thread that has entered \p host's namespace. Threads \p fn starts (and the
  /// sockets they open) belong to that namespace too: e.g. a Fast DDS participant created in fn.
  /// With \p fifo_priority > 0 the thread (and what it starts) runs under SCHED_FIFO, if allowed.
  template <typename Fn>
  void inNamespace(const std::string& host, Fn&& fn, int fifo_priority = 0) {
    std::string error;
    std::thread t([&] {
      if (fifo_priority > 0) {
        sched_param sp{};
        sp.sched_priority = fifo_priority;
        ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp);
      }
      const int fd = ::open(("/var/run/netns/" + ns(host)).c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0 || ::setns(fd, CLONE_NEWNET) != 0) {
        error = "setns " + ns(host) + " failed";
        if (fd >= 0) ::close(fd);
        return;
      }
      ::close(fd);
      try {
        fn();
      } catch (const std::exception& e) {
        error = e.what();
      }
    });
    t.join();
    if (!error.empty()) throw std::runtime_error(error);
  }

  /// Namespaces of earlier runs whose test process no longer exists: processes inside are
  /// killed, the namespaces deleted (their links and tables go with them).
  static void removeLeftovers() {
    std::vector<std::string> stale;
    std::istringstream list(shell(toolPath("ip") + " netns list").output);
    for (std::string line; std::getline(list, line);) {
      const std::string name = line.substr(0, line.find(' '));
      if (name.rfind(kPrefix, 0) != 0) continue;
      const std::string rest = name.substr(std::string(kPrefix).size());
      const long pid = std::strtol(rest.c_str(), nullptr, 10);
      if (pid > 0 && pid != ::getpid() && !std::filesystem::exists("/proc/" + std::to_string(pid)))
        stale.push_back(name);
    }
    teardown(stale);
  }

 private:
  void build(const std::vector<std::string>& hosts, int subnet) {
    const std::string br = base_ + "br";
    run("ip netns add " + br);
    namespaces_.push_back(br);
    run("ip -n " + br + " link set lo up");
    // No IGMP snooping: the bridge floods multicast (SPDP discovery) to every port.
    run("ip -n " + br + " link add br0 type bridge mcast_snooping 0");
    run("ip -n " + br + " link set br0 up");
    int k = 0;
    for (const auto& h : hosts) {
      ++k;
      const std::string ns = base_ + h;
      const std::string port = "p" + std::to_string(k);
      run("ip netns add " + ns);
      namespaces_.push_back(ns);
      hosts_[h] = ns;
      addresses_[h] = "10." + std::to_string(subnet) + ".0." + std::to_string(k);
      // Created directly inside the two namespaces: the pair never exists in the root namespace.
      run("ip link add " + std::string(kLink) + " netns " + ns + " type veth peer name " + port +
          " netns " + br);
      run("ip -n " + br + " link set " + port + " master br0 up");
      run("ip -n " + ns + " addr add " + addresses_[h] + "/24 dev " + kLink);
      run("ip -n " + ns + " link set " + kLink + " up");
      run("ip -n " + ns + " link set lo up");
      // No route is needed: Fast DDS sends its discovery multicast (239.255.0.1) out of each
      // interface by address (IP_MULTICAST_IF), and everything else to the peers' addresses.
      // The namespace's own table; its input chain is where loss and outages are applied
      // (after IP reassembly: one decision per UDP datagram, however many fragments it had).
      nft(h, "add table inet tauguard_lab");
      nft(h,
          "add chain inet tauguard_lab input { type filter hook input priority 0; policy accept; "
          "}");
      nft(h,
          "add chain inet tauguard_lab outage { type filter hook input priority -10; policy "
          "accept; }");
    }
  }
  static void teardown(const std::vector<std::string>& names) {
    const std::string ip = toolPath("ip");
    for (int round = 0; round < 2; ++round) {
      bool any = false;
      for (const auto& n : names) {
        std::istringstream pids(shell(ip + " netns pids " + n).output);
        for (long pid; pids >> pid;) {
          if (pid > 0 && pid != ::getpid())
            ::kill(static_cast<pid_t>(pid), round == 0 ? SIGTERM : SIGKILL);
          any = true;
        }
      }
      if (!any) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    for (auto it = names.rbegin(); it != names.rend(); ++it) shell(ip + " netns del " + *it);
  }
  void run(const std::string& cmd) {
    const std::string full = cmd.rfind("ip ", 0) == 0 ? ip_ + cmd.substr(2) : cmd;
    const CommandResult r = shell(full);
    if (r.rc != 0)
      throw std::runtime_error(full + ": exit " + std::to_string(r.rc) + ": " + r.output);
  }

  std::string ip_, nft_, base_;
  std::vector<std::string> namespaces_;
  std::map<std::string, std::string> hosts_, addresses_;
};

}  // namespace tauguard::test
