#pragma once
// The scene model of bsn-render and its line-based file format (docs/scene-format.md): meshes
// with a transform and a material, one pinhole camera, point lights. Only what a scene needs.

#include "method.hpp"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace bsn_render {

/// The coefficients of the seed paper's lighting model (shading.hpp). Ka and Kd are coloured
/// (`color` times the scalar), Ks and Kr are grey: highlights and mirror images keep the light's
/// colour, as in the paper's equations.
struct Material {
    std::string name;
    glm::vec3 color{0.8f};   ///< albedo in [0, 1] per channel
    float ambient = 0.1f;    ///< Ka = ambient * color
    float diffuse = 0.7f;    ///< Kd = diffuse * color
    float specular = 0.3f;   ///< Ks
    float shininess = 32.f;  ///< n, the exponent of (R.V)
    float reflect = 0.0f;    ///< Kr, weight of the mirror-reflected intensity
};

struct PointLight {
    glm::vec3 position{0.f};
    glm::vec3 intensity{1.f};  ///< Ip per channel; attenuated by 1/d as in the paper
};

struct CameraSpec {
    glm::vec3 position{0.f, -5.f, 0.f};
    glm::vec3 lookAt{0.f};
    glm::vec3 up{0.f, 0.f, 1.f};
    float fovDegrees = 40.f;  ///< vertical field of view
};

/// Where an object's triangles come from: a built-in generator or a mesh file.
struct MeshSource {
    enum class Kind { Generator, File };
    Kind kind = Kind::Generator;
    std::string name;             ///< generator name, or the file path as written in the scene
    std::filesystem::path path;   ///< File: resolved against the scene file's folder
    /// File: shade with the file's own vertex normals. Default: bsnormal computes them from the
    /// positions, as for the generators and as the seed paper does.
    bool fileNormals = false;
};

/// The axis of a mesh that points up. The world is z-up; most mesh files (OBJ) are y-up, with
/// their front towards +z.
enum class UpAxis { Z, Y };

/// "y" or "z" (the scene key `up`, the flag `--up`); nothing for anything else.
std::optional<UpAxis> parseUpAxis(std::string_view text);
/// "file" (true: the file's own normals) or "computed" (false), as the key `normals` and the flag
/// `--normals` spell it; nothing for anything else.
std::optional<bool> parseNormalsSource(std::string_view text);

/// The built-in generators: the seed paper's Ball (UV sphere 32x16), Torus (48x12), Cone (32
/// segments), Icosphere (80 triangles) from the project's suite, and `plane`, a 2x2 square in z = 0
/// of two triangles (a floor).
inline constexpr std::string_view kGenerators[] = {"ball", "torus", "cone", "icosphere", "plane"};
inline bool isGenerator(std::string_view name) {
    return std::find(std::begin(kGenerators), std::end(kGenerators), name) != std::end(kGenerators);
}

struct SceneObject {
    MeshSource mesh;
    std::size_t material = 0;              ///< index into Scene::materials
    UpAxis up = UpAxis::Z;                 ///< first, the mesh is turned so that this axis points to +z
    bool fit = false;                      ///< then scaled and moved into [-1,1]^2 x [0,2]
    glm::mat4 transform{1.f};              ///< then the transforms, in the order written
    std::optional<ShadingMethod> method;   ///< overrides the run's method (e.g. flat for a floor)
    std::optional<float> creaseDegrees;    ///< default: the generator's own (cone: 60), else 180
    int line = 0;                          ///< where it was defined, for messages
};

/// "object on line 7 (suzanne.obj)", or "object (suzanne.obj)" for one not from a file: how
/// messages name an object.
std::string describe(const SceneObject& object);

struct Scene {
    CameraSpec camera;
    std::vector<PointLight> lights;
    glm::vec3 ambient{1.f};       ///< Ia
    glm::vec3 background{0.f};    ///< intensity of a ray that hits nothing
    int bounces = 1;              ///< mirror reflections followed per camera ray
    std::vector<Material> materials{Material{"default"}};  ///< [0]: for objects that name none
    std::vector<SceneObject> objects;
};

/// A scene file that cannot be used; what() is "FILE:LINE: what is wrong and what was expected".
class SceneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Parses scene text. `sourceName` names it in messages; relative mesh paths are resolved against
/// `baseDir`. Throws SceneError for anything it cannot use (nothing is skipped silently).
Scene parseScene(std::string_view text, const std::string& sourceName, const std::filesystem::path& baseDir);

/// Reads and parses a scene file (mesh paths relative to the file's folder). Throws SceneError.
Scene loadSceneFile(const std::filesystem::path& file);

}  // namespace bsn_render
