// The law's faults are reported to every reader (issue 11 §6, "Failures must act and be
// reported"), with the real processes on DDS domain 230: a task_target so far away that the
// impedance's torque is not finite makes the controller drop level b (kImpedanceFailed); every
// torque_command carries law_faults = 2 while it lasts, the controller and the bridge log its
// start and its end, the monitor shows it in --json ("law_faults") and in text (FAULT line).
// A sound target ends it.
#include <gtest/gtest.h>
#include <signal.h>

#include <Eigen/Geometry>

#include <fstream>
#include <sstream>
#include <thread>

#include "apps/launch/system_recorder.hpp"
#include "services/model/kinematics.hpp"
#include "services/model/urdf_loader.hpp"
#include "tests/apps/system/system_harness.hpp"

namespace tauguard::test {
namespace {

const std::string kJustin = source("config/robots/justin19.urdf");

msg::TaskTarget target(std::uint64_t seq, const Eigen::Vector3d& p, const Eigen::Quaterniond& o) {
  msg::TaskTarget t;
  t.seq(seq);
  t.position({p.x(), p.y(), p.z()});
  t.orientation({o.w(), o.x(), o.y(), o.z()});
  return t;
}

std::size_t countFaulted(const std::map<std::uint64_t, msg::TorqueCommand>& c, std::uint8_t bits) {
  std::size_t n = 0;
  for (const auto& [seq, cmd] : c) n += cmd.law_faults() == bits;
  return n;
}

TEST(LawFaultReport, AnUnreachableTargetDropsLevelBAndEveryReaderSeesItStartAndEnd) {
  System sys(230);
  Recorder rec(sys.domain());
  const auto monitor_json = sys.start("monitor", {"--json"}, "monitor_json");
  const auto monitor_text = sys.start("monitor", {}, "monitor_text");
  sys.start("collision_server", {"--robot", "justin19"});
  sys.start("controller",
            {"--robot", kJustin});  // no scene: the Cartesian target comes from task_target
  sys.start("sim_bridge", {"--robot", kJustin, "--q0", homePosture(), "--steps", "100000"});
  ASSERT_TRUE(
      rec.waitForCommands([](const auto& c) { return c.size() > 500; }, std::chrono::seconds(60)))
      << "no control";
  const auto before = rec.commands();
  EXPECT_EQ(countFaulted(before, 0), before.size()) << "law faults before any bad input";

  // The right TCP at the home posture: a target the impedance can act on.
  const model::Model m = model::loadUrdfFile(kJustin);
  model::Data d(m);
  Eigen::VectorXd q(m.nv);
  std::stringstream home(homePosture());
  for (int k = 0; k < m.nv; ++k) {
    std::string v;
    std::getline(home, v, ',');
    q[k] = std::stod(v);
  }
  model::forwardKinematics(m, d, q);
  const model::SE3 X = model::linkPlacement(m, d, m.linkIndex("right_tcp"));
  const Eigen::Quaterniond o(X.R);

  dds::Writer<msg::TaskTarget, msg::TaskTargetPubSubType> writer(rec.participant(), "task_target");
  ASSERT_TRUE(writer.waitForMatched(1, std::chrono::seconds(20)));
  writer.write(target(1, Eigen::Vector3d(1e308, 0.0, 0.0),
                      o));  // finite, but K e overflows: tau_imp not finite
  ASSERT_TRUE(rec.waitForCommands([](const auto& c) { return countFaulted(c, 2) > 1500; },
                                  std::chrono::seconds(60)))
      << "no command carried law_faults = 2 (level b dropped)";
  writer.write(target(2, X.p, o));
  ASSERT_TRUE(rec.waitForCommands(
      [](const auto& c) {
        bool faulted = false;
        std::size_t after = 0;
        for (const auto& [seq, cmd] : c) {
          faulted = faulted || cmd.law_faults() != 0;
          after += faulted && cmd.law_faults() == 0;
        }
        return after > 1500;
      },
      std::chrono::seconds(60)))
      << "the fault did not end with a sound target";
  const auto commands = rec.commands();
  EXPECT_EQ(countFaulted(commands, 1) + countFaulted(commands, 3), 0u)
      << "M(q) is sound: no safe torque";
  std::this_thread::sleep_for(
      std::chrono::milliseconds(1500));  // the monitors print their next second
  sys.stop(monitor_json, SIGINT);
  sys.stop(monitor_text, SIGINT);

  const std::string controller = sys.log("controller");
  EXPECT_NE(controller.find("law fault: impedance damping undefined: level b dropped"),
            std::string::npos)
      << controller;
  EXPECT_NE(controller.find("law fault ended: impedance damping undefined"), std::string::npos)
      << controller;
  const std::string bridge = sys.log("sim_bridge");
  EXPECT_NE(bridge.find("the controller reports a law fault: impedance failed: level b dropped"),
            std::string::npos)
      << bridge;
  EXPECT_NE(bridge.find("the controller's law faults ended"), std::string::npos) << bridge;

  // JSON: a second with faulted commands, the controller's counts, and seconds without.
  std::istringstream json(sys.log("monitor_json"));
  bool faulted_second = false, counted = false, clear_after = false;
  for (std::string line; std::getline(json, line);) {
    if (line.find("\"seen\":\"impedance failed: level b dropped\"") != std::string::npos &&
        line.find("\"commands_with_faults\":0") == std::string::npos)
      faulted_second = true;
    if (line.find("\"impedance_fault_cycles\":0") == std::string::npos &&
        line.find("\"impedance_fault_cycles\":") != std::string::npos)
      counted = true;
    if (faulted_second &&
        line.find("\"law_faults\":{\"now\":\"none\",\"seen\":\"none\"") != std::string::npos)
      clear_after = true;
  }
  EXPECT_TRUE(faulted_second && counted && clear_after)
      << faulted_second << counted << clear_after << "\n"
      << sys.log("monitor_json");
  const std::string text = sys.log("monitor_text");
  EXPECT_NE(text.find("FAULT: law: impedance failed: level b dropped in "), std::string::npos)
      << text;
}

}  // namespace
}  // namespace tauguard::test
