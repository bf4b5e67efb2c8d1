#include "apps/launch/cpu_plan.hpp"

#include <algorithm>
#include <stdexcept>

#include "services/common/cli_args.hpp"
#include "services/node/cpu_affinity.hpp"

namespace tauguard::launch {

namespace {

std::string cpuList(const std::vector<int>& cpus) {
  std::string s;
  for (int c : cpus) s += (s.empty() ? "" : ",") + std::to_string(c);
  return s;
}

void placeOne(ProcessSpec& s, const std::string& cpus) {
  if (std::find(s.args.begin(), s.args.end(), "--cpus") != s.args.end())
    throw std::invalid_argument("--loop-cpu: " + s.name +
                                " already has --cpus (give one placement, not both)");
  s.args.insert(s.args.end(), {"--cpus", cpus});
}

}  // namespace

bool onLoopPath(const std::string& name) {
  static const char* const kLoop[] = {"sim_bridge", "robot_bridge", "controller",
                                      "udp_ping",   "udp_pong",     "dds_ping",
                                      "dds_pong"};
  return std::find(std::begin(kLoop), std::end(kLoop), name) != std::end(kLoop);
}

CpuPlan CpuPlan::split(int loop_cpu, const std::vector<int>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), loop_cpu) == allowed.end())
    throw std::invalid_argument("--loop-cpu " + std::to_string(loop_cpu) +
                                ": not a CPU this process may use (" + cpuList(allowed) + ")");
  CpuPlan p;
  p.loop_cpu = loop_cpu;
  for (int c : allowed)
    if (c != loop_cpu) p.others.push_back(c);
  if (p.others.empty())
    throw std::invalid_argument("--loop-cpu " + std::to_string(loop_cpu) +
                                ": it is the only CPU this process may use; the other "
                                "processes need another one");
  return p;
}

CpuPlan CpuPlan::forLoopCpu(long n) {
  if (n < 0 || n >= CPU_SETSIZE)
    throw std::invalid_argument("--loop-cpu " + std::to_string(n) + ": not a CPU number");
  return split(static_cast<int>(n), node::allowedCpus());
}

void CpuPlan::place(RunPlan& plan) const {
  if (!active()) return;
  const std::string loop = std::to_string(loop_cpu), rest = cpuList(others);
  for (ProcessSpec& s : plan.services) placeOne(s, onLoopPath(s.name) ? loop : rest);
  placeOne(plan.driver, onLoopPath(plan.driver.name) ? loop : rest);
}

std::string CpuPlan::describe() const {
  if (!active()) return "none (the scheduler places every process)";
  return "the loop (bridge, controller) on CPU " + std::to_string(loop_cpu) +
         ", the other processes on CPU " + cpuList(others);
}

CpuPlan loopCpuPlan(long n) {
  try {
    return CpuPlan::forLoopCpu(n);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

}  // namespace tauguard::launch
