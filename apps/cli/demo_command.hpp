#pragma once
namespace tauguard::cli {
/// `tauguard demo [--out DIR] [--duration S] [--json]`; argv[0] is "demo".
int demoMain(int argc, char** argv);
}  // namespace tauguard::cli
