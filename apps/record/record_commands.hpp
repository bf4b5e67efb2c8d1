#pragma once
/// \file
/// `tauguard record`, `tauguard replay` and `tauguard target` (docs/recording.md).

namespace tauguard::record {

/// tauguard record --out FILE.mcap [--topics a,b] [--compression zstd|lz4|none] [--duration S]
int recordMain(int argc, char** argv);
/// tauguard replay FILE.mcap [--fast] [--topics a,b] [--wait-subscribers N]
int replayMain(int argc, char** argv);

}  // namespace tauguard::record
