// tauguard target: publishes task_target, the controller's Cartesian impedance target.
#include "target_command.hpp"

#include <cmath>
#include <iostream>
#include <thread>

#include "controller/parameters.hpp"
#include "idl/tauguard_msgsPubSubTypes.h"
#include "services/common/cli_args.hpp"
#include "services/common/paths.hpp"
#include "services/dds/endpoints.hpp"
#include "services/node/node_runtime.hpp"

namespace tauguard::record {
namespace {

constexpr const char* kUsage =
    "usage: tauguard target --link LINK --position x,y,z [--orientation w,x,y,z] [--config YAML] "
    "[--stiffness-translational K] [--stiffness-rotational K] [--wait S] [DDS options]\n";

}  // namespace

int targetMain(int argc, char** argv) {
  std::string link, config = configDir() + "/controller.yaml";
  std::vector<double> position, orientation = {1, 0, 0, 0};
  double k_t = 0, k_r = 0, wait_s = 120;
  node::ProcessOptions options;
  try {
    options = node::processOptions(argc, argv);
    ArgReader args(argc, argv);
    while (args.next()) {
      if (args.isHelp()) {
        std::cout
            << kUsage
            << "Publishes task_target (reliable, transient local): the desired pose, world frame, "
               "of the controller's\n"
               "Cartesian task. The controller takes it when it runs without --scene (a scene "
               "gives the target\n"
               "itself); it drops a target that is not finite or whose quaternion is not of unit "
               "norm. task_target\n"
               "has no link field: the task is on the controller config's cartesian.link, so "
               "--link must name it\n"
               "(checked against --config). Waits until a controller's reader matched and "
               "acknowledged the target.\n"
               "  --link LINK                 the task's link (the config's cartesian.link)\n"
               "  --position x,y,z            [m], world\n"
               "  --orientation w,x,y,z       unit quaternion, world (default 1,0,0,0)\n"
               "  --config YAML               the controller's parameters (default "
               "config/controller.yaml)\n"
               "  --stiffness-translational K [N/m], default: the configured value\n"
               "  --stiffness-rotational K    [Nm/rad], default: the configured value\n"
               "  --wait S                    for the controller (default 120 s); exit 1 after\n"
            << node::processOptionsHelp();
        return 0;
      } else if (args.is("--link")) {
        link = args.value();
      } else if (args.is("--position")) {
        position = parseNumberList(args.value(), "--position");
        if (position.size() != 3) throw UsageError("--position takes 3 numbers x,y,z");
      } else if (args.is("--orientation")) {
        orientation = parseNumberList(args.value(), "--orientation");
        if (orientation.size() != 4) throw UsageError("--orientation takes 4 numbers w,x,y,z");
        const double norm =
            std::sqrt(orientation[0] * orientation[0] + orientation[1] * orientation[1] +
                      orientation[2] * orientation[2] + orientation[3] * orientation[3]);
        // The controller drops a quaternion more than 1e-3 from unit norm: refuse it here.
        if (std::abs(norm - 1.0) > 1e-3)
          throw UsageError("--orientation has norm " + std::to_string(norm) +
                           ": a unit quaternion is needed");
        for (double& v : orientation) v /= norm;
      } else if (args.is("--config")) {
        config = args.value();
      } else if (args.is("--stiffness-translational")) {
        k_t = args.number(0);
      } else if (args.is("--stiffness-rotational")) {
        k_r = args.number(0);
      } else if (args.is("--wait")) {
        wait_s = args.number(0);
      } else {
        args.unknown();
      }
    }
    if (link.empty()) throw UsageError("--link is required");
    if (position.empty()) throw UsageError("--position is required");
  } catch (const std::exception& e) {
    std::cerr << "tauguard target: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    const controller::Config cfg = controller::loadConfigFile(config);
    if (!cfg.cartesian.enabled) {
      std::cerr << "tauguard target: " << config
                << ": cartesian.enabled is false: the controller has no Cartesian task\n";
      return 2;
    }
    if (link != cfg.cartesian.link) {
      std::cerr << "tauguard target: --link " << link << ": the controller's Cartesian task is on "
                << cfg.cartesian.link << " (" << config
                << ", cartesian.link); task_target has no link field and moves that one\n";
      return 2;
    }
    node::installStopHandlers();
    // With DDS Security a target is the operator's (the identity allowed to publish it).
    if (options.dds.security_identity.empty()) options.dds.security_identity = "operator";
    dds::Participant participant(options.dds, "target");
    dds::Writer<msg::TaskTarget, msg::TaskTargetPubSubType> writer(participant, "task_target");
    msg::TaskTarget t;
    // A later target has a larger seq, whichever process sent it.
    t.seq(static_cast<std::uint64_t>(dds::systemNs()));
    for (int k = 0; k < 3; ++k) t.position()[static_cast<std::size_t>(k)] = position[k];
    for (int k = 0; k < 4; ++k) t.orientation()[static_cast<std::size_t>(k)] = orientation[k];
    t.stiffness_translational(k_t);
    t.stiffness_rotational(k_r);
    const auto timeout = std::chrono::milliseconds(static_cast<long>(wait_s * 1000));
    if (!writer.waitForMatched(1, timeout)) {
      std::cerr << "tauguard target: no task_target reader (controller) matched in " << wait_s
                << " s on domain " << options.dds.domain_id << "\n";
      return 1;
    }
    writer.write(t);
    if (!writer.waitForAcknowledgments(timeout)) {
      std::cerr << "tauguard target: the target was not acknowledged in " << wait_s << " s\n";
      return 1;
    }
    std::cout << "target: " << link << " at " << position[0] << "," << position[1] << ","
              << position[2] << " orientation " << orientation[0] << "," << orientation[1] << ","
              << orientation[2] << "," << orientation[3] << " (" << writer.matched()
              << " readers acknowledged)\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tauguard target: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tauguard::record
