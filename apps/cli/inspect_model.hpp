#pragma once
namespace tauguard::cli {
/// `tauguard inspect model <urdf> [--q ...] [--dq ...] [--frame NAME] [--json]`; argv[0] is
/// "model".
int inspectModelMain(int argc, char** argv);
}  // namespace tauguard::cli
