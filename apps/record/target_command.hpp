#pragma once
/// \file
/// `tauguard target --link L --position x,y,z [--orientation w,x,y,z]`: publishes task_target.

namespace tauguard::record {
int targetMain(int argc, char** argv);
}  // namespace tauguard::record
