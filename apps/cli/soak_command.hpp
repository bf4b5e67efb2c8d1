#pragma once
namespace tauguard::cli {
/// `tauguard soak [--duration S] [--warmup S] [--domain N] [--csv FILE] [--json] [real-time
/// options]`: the whole system in real time for a long run; resident memory and deadline misses per
/// process.
int soakMain(int argc, char** argv);
}  // namespace tauguard::cli
