#pragma once
// The scenes compiled into bsn-render: the files scenes/default.scene and scenes/stage.scene.

#include "scene.hpp"

#include <filesystem>
#include <string_view>

namespace bsn_render {

/// The folder that holds bsn-render's scenes/ and models/: <prefix>/share/bsnormal/render when
/// the program runs from an install tree, else the source folder examples/render it was built from.
std::filesystem::path dataDirectory();

/// The text of scenes/default.scene, as compiled in. Its mesh file paths are relative to the
/// scenes/ folder of dataDirectory().
std::string_view defaultSceneText();

/// The default scene: the seed paper's Ball, Monkey (models/suzanne.obj) and Torus on a floor.
/// The Monkey is read from dataDirectory() when the scene's meshes are loaded.
Scene defaultScene();

/// The stage's close-up camera (--view close): nearer, narrower and a little above the stage's,
/// aimed at the upper half of the fitted object (in [-1,1]^2 x [0,2]), so that the faces of a
/// coarse mesh are large on screen.
CameraSpec closeUpCamera();

/// The stage (floor, lights, camera) with `object` added (its mesh, up axis and crease angle as
/// given), fitted onto the floor and with the stage's material `model`.
Scene stageScene(SceneObject object);

}  // namespace bsn_render
