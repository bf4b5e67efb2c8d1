#pragma once
/// \file
/// The viewer and the recorder run beside the control loop and must not take its CPU: they
/// lower their own scheduling priority (nice) before they create any thread, so that every
/// thread of theirs (DDS receive threads, the tap, the server's I/O, the writer) inherits it.
/// On a machine where the control processes and the viewer share cores, the scheduler then
/// gives the control loop the CPU first (nice 10 weighs about a tenth of nice 0); the viewer
/// gets what is left, and its best-effort readers and rate caps absorb the rest.

#include <sched.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace tauguard::record {

/// Sets the calling thread's nice value to \p nice (0: leaves it); with \p idle its policy to
/// SCHED_IDLE instead (it then runs only on CPU time no other thread wants: on a saturated
/// machine the viewer starves and drops, the loop never waits). Returns "" or why not.
inline std::string runInBackground(int nice, bool idle = false) {
  if (idle) {
    sched_param p{};
    p.sched_priority = 0;
    if (::sched_setscheduler(0, SCHED_IDLE, &p) != 0)
      return std::string("sched_setscheduler(SCHED_IDLE): ") + std::strerror(errno);
    return "";
  }
  if (nice == 0) return "";
  errno = 0;
  if (::setpriority(PRIO_PROCESS, 0, nice) != 0)
    return std::string("setpriority(") + std::to_string(nice) + "): " + std::strerror(errno);
  return "";
}

}  // namespace tauguard::record
