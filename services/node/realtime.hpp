#pragma once
/// \file
/// Real-time scheduling for the control processes: SCHED_FIFO priority, locked memory and CPU
/// affinity, chosen on the command line or in the environment and applied once at start-up,
/// before the DDS participant exists, so that every thread Fast DDS creates afterwards
/// (receive, event, data-sharing listener threads) inherits them.
///
/// Without these options a process runs under the normal time-sharing scheduler; on a loaded
/// machine a woken control thread then waits for the time slices of whatever else runs.

#include <stdexcept>
#include <string>
#include <vector>

namespace tauguard::node {

struct RealtimeOptions {
  int fifo_priority = 0;  ///< 0: normal scheduling; 1..99: SCHED_FIFO at this priority
  bool lock_memory = false;
  std::vector<int> cpus;  ///< empty: any CPU
};

/// Fills RealtimeOptions from the environment (TAUGUARD_RT_PRIORITY, TAUGUARD_LOCK_MEMORY=1,
/// TAUGUARD_CPUS), then consumes --rt-priority N, --lock-memory and --cpus LIST from argv
/// (removed, so the caller parses the rest). \throws std::invalid_argument on a bad value.
RealtimeOptions realtimeOptions(int& argc, char** argv);

/// Help text for the options above.
const char* realtimeOptionsHelp();

/// The options as command-line arguments (to pass them on to a child process).
std::vector<std::string> realtimeArguments(const RealtimeOptions& options);

/// Applies the options to the calling process. \throws std::runtime_error naming the option
/// and the system's reason (e.g. "needs CAP_SYS_NICE") when the kernel refuses: a control
/// process asked to run in real time does not silently run without it. Logs the scheduling the
/// process then runs under.
void applyRealtime(const RealtimeOptions& options);

/// One line describing the scheduling the process now runs under (for the log).
std::string describeScheduling();

}  // namespace tauguard::node
