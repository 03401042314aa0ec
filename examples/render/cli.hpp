#pragma once
// bsn-render's command line: what to render, how, and where to write it.

#include "method.hpp"
#include "scene.hpp"
#include "shading.hpp"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace bsn_render {

struct CommandLine {
    enum class Source { DefaultScene, SceneFile, Model, MeshFile };
    enum class Terminator { Off, On, Both };  ///< also the values of --bend-reflections

    Source source = Source::DefaultScene;
    std::filesystem::path sceneFile, meshFile;
    std::string model;                                   ///< a generator name, for Source::Model
    UpAxis up = UpAxis::Z;                               ///< Source::MeshFile: the file's up axis
    bool fileNormals = false;                            ///< Source::MeshFile: shade with the file's normals
    std::optional<float> creaseDegrees;                  ///< Model, MeshFile: overrides the mesh's own
    std::vector<ShadingMethod> methods{ShadingMethod{}};  ///< one, or several with --compare
    bool compare = false;
    Terminator terminator = Terminator::On;
    ShadingMode shading = ShadingMode::Paper;
    Terminator bendReflections = Terminator::On;         ///< --bend-reflections off|on|both
    bool closeUp = false;                                ///< --view close: the stage's close-up camera
    float turnDegrees = 0.f;                             ///< --turn: Model, MeshFile, about the up axis
    int width = 800, height = 600;                       ///< of one picture (one panel)
    std::filesystem::path out = "bsn-render.png";
    std::optional<int> bounces;                          ///< overrides the scene's
    int samples = 1, threads = 0, columns = 0;           ///< columns 0: up to 4 per row
    bool progress = true;
    bool help = false, printDefaultScene = false;
};

/// A command line that cannot be used; what() says which flag and why.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

CommandLine parseCommandLine(int argc, const char* const* argv);

/// The text of --help: every flag, its default, and an example.
std::string helpText();

}  // namespace bsn_render
