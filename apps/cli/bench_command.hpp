#pragma once
namespace tauguard::cli {
/// `tauguard bench [--json] [--filter REGEX] [--repetitions N] [--min-time S]`; argv[0] is "bench".
int benchMain(int argc, char** argv);
}  // namespace tauguard::cli
