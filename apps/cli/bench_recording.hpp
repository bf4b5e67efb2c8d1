#pragma once
namespace tauguard::cli {
/// `tauguard bench recording [--duration S] [--file FILE.mcap] ...`: the size of an MCAP
/// recording of the soak at 1 kHz, per topic, against the goal of issue 15 (< 50 MB per minute);
/// argv[0] is "recording". docs/viz.md.
int benchRecordingMain(int argc, char** argv);
}  // namespace tauguard::cli
