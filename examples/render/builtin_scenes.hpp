#pragma once
// The scenes compiled into bsn-render: the files scenes/default.scene and scenes/stage.scene.

#include "scene.hpp"

#include <string_view>

namespace bsn_render {

/// The text of scenes/default.scene, as compiled in.
std::string_view defaultSceneText();

/// The default scene: the seed paper's Ball and Torus on a floor.
Scene defaultScene();

/// The stage (floor, lights, camera) with one object from `source` fitted onto it.
Scene stageScene(const MeshSource& source);

}  // namespace bsn_render
