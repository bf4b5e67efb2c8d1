#pragma once
/// \file
/// Foxglove's published JSON schemas (@foxglove/schemas, generated into the build by
/// web/tools/export_schemas.js): the derived channels' schemas.

namespace tauguard::viz {
extern const char* const kFrameTransformsSchema;  ///< foxglove.FrameTransforms
extern const char* const kSceneUpdateSchema;      ///< foxglove.SceneUpdate
}  // namespace tauguard::viz
