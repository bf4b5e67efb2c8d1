#pragma once
/// \file
/// `tauguard experiment <name> [--json] [--out DIR] [--inproc]`: the paper's experiments and
/// figures (issue 6). argv[0] is "experiment".

namespace tauguard::experiments {

/// Exit codes: 0 all checks passed, 1 a check failed or the run failed, 2 bad usage,
/// 3 the requested mode is not available for this experiment.
int experimentMain(int argc, char** argv);

}  // namespace tauguard::experiments
