#pragma once
/// \file
/// Where the processes of a system run (`--loop-cpu N` of demo, soak and bench latency): the
/// control loop's critical path, the bridge and the controller (and the two ends of the
/// benchmark's ping-pongs, so its baselines are placed alike), on CPU N; every other process
/// (collision server, monitor, viewer, recorder, obstacle sources) on the other CPUs this
/// process may use.
///
/// Why (docs/latency.md, "Where the pipeline's time goes"): every hop of the loop wakes a
/// thread of another process. Left to the scheduler, that thread is often placed on an idle
/// CPU, which first has to leave its idle state; on the 2-core VM this project is measured on
/// that costs 30-40 us per wake-up (perf sched: the woken thread's scheduling delay), more
/// than the controller's whole step. On one CPU the loop's hops are a context switch each, and
/// the collision server, woken by the same state, takes the idle CPU's wake-up off the path.
/// Off by default: placement is the deployment's choice (containers have cpusets, a robot PC
/// isolated cores), and pinned processes cannot move to a free CPU when others load theirs.

#include <string>
#include <vector>

#include "apps/launch/launcher.hpp"

namespace tauguard::launch {

/// The processes of the loop's critical path, by their launcher names.
bool onLoopPath(const std::string& process_name);

struct CpuPlan {
  int loop_cpu = -1;        ///< -1: no plan, the scheduler places every process
  std::vector<int> others;  ///< the CPUs of every process off the loop's path

  bool active() const { return loop_cpu >= 0; }

  /// The loop on \p loop_cpu, the rest on the other CPUs of \p allowed. \throws
  /// std::invalid_argument naming --loop-cpu and the reason: \p loop_cpu is not one of
  /// \p allowed, or it is the only one (nothing left for the other processes).
  static CpuPlan split(int loop_cpu, const std::vector<int>& allowed);

  /// The plan of `--loop-cpu N` for this process: split(N, node::allowedCpus()). \throws
  /// std::invalid_argument as split(), and for a negative N.
  static CpuPlan forLoopCpu(long n);

  /// Appends `--cpus` to every process of \p plan (services and driver): the loop's path on
  /// loop_cpu, the others on the other CPUs. Nothing when inactive. \throws
  /// std::invalid_argument if a process already has --cpus (two placements would contradict).
  void place(RunPlan& plan) const;

  /// "the loop (bridge, controller) on CPU 1, the other processes on CPU 0" (or "none").
  std::string describe() const;
};

/// CpuPlan::forLoopCpu(n) for a command's `--loop-cpu N`, its refusal a UsageError
/// (services/common/cli_args.hpp: the command prints it with its usage and exits 2).
CpuPlan loopCpuPlan(long n);

}  // namespace tauguard::launch
