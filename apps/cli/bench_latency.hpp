#pragma once
namespace tauguard::cli {
/// `tauguard bench latency [--duration S] [--pingpong-count N] [--security DIR | --compare-security
/// DIR] [--json]`; argv[0] is "latency".
int benchLatencyMain(int argc, char** argv);
}  // namespace tauguard::cli
