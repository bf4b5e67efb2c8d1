#include "observer_copy.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace tauguard::dds {

bool observedStream(const std::string& topic) {
  static constexpr std::array<const char*, 4> kStreams = {"joint_state", "torque_command",
                                                          "contact_pairs", "controller_status"};
  for (const char* s : kStreams)
    if (topic == s) return true;
  return false;
}

namespace detail {

bool copyThreadScheduling() {
  sched_param none{};
  none.sched_priority = 0;
  const int sched_error = pthread_setschedparam(pthread_self(), SCHED_OTHER, &none);
  const bool normal = sched_error == 0;
  // setpriority on a thread id sets that thread's nice value (Linux).
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int inherited = getpriority(PRIO_PROCESS, tid);  // a nicer process stays as nice
  const bool nice = (errno == 0 && inherited >= 10) || setpriority(PRIO_PROCESS, tid, 10) == 0;
  if (!normal || !nice)  // the copies still flow, at whatever priority the thread inherited
    std::fprintf(stderr, "observer copy thread: the kernel refused %s: %s\n",
                 !normal ? "SCHED_OTHER" : "nice 10", std::strerror(!normal ? sched_error : errno));
  return normal && nice;
}

}  // namespace detail
}  // namespace tauguard::dds
