#pragma once
namespace tauguard::cli {
/// `tauguard bench latency [--duration S] [--block S] [--domain N] [--security DIR |
/// --compare-security DIR] [--json]` (docs/latency.md); argv[0] is "latency".
int benchLatencyMain(int argc, char** argv);
}  // namespace tauguard::cli
