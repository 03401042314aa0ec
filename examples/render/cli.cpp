#include "cli.hpp"

#include "scene.hpp"

#include <algorithm>
#include <string_view>

namespace bsn_render {
namespace {

int parseInt(std::string_view flag, std::string_view text, int low, int high) {
    const std::optional<int> value = parseWholeNumber(text, low, high);
    if (!value)
        throw UsageError(std::string(flag) + ": expected a whole number in " + std::to_string(low) + ".." +
                         std::to_string(high) + ", got '" + std::string(text) + "'");
    return *value;
}

std::vector<ShadingMethod> parseMethodList(std::string_view flag, std::string_view text) {
    std::vector<ShadingMethod> methods;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t comma = std::min(text.find(',', start), text.size());
        try {
            methods.push_back(parseMethod(text.substr(start, comma - start)));
        } catch (const std::invalid_argument& e) {
            throw UsageError(std::string(flag) + ": " + e.what());
        }
        start = comma + 1;
    }
    return methods;
}

}  // namespace

CommandLine parseCommandLine(int argc, const char* const* argv) {
    CommandLine cli;
    bool sourceGiven = false, methodGiven = false;
    std::vector<std::string_view> meshOnly;   // flags that describe the --mesh file
    std::vector<std::string_view> stageOnly;  // flags that describe the --mesh or --model object
    auto setSource = [&](std::string_view flag, CommandLine::Source source) {
        if (sourceGiven) throw UsageError(std::string(flag) + ": give only one of --scene, --model and --mesh");
        sourceGiven = true;
        cli.source = source;
    };
    for (int i = 1; i < argc; ++i) {
        const std::string_view flag = argv[i];
        auto value = [&]() -> std::string_view {
            if (i + 1 >= argc) throw UsageError(std::string(flag) + ": missing its value");
            return argv[++i];
        };
        if (flag == "--help" || flag == "-h") {
            cli.help = true;
        } else if (flag == "--print-default-scene") {
            cli.printDefaultScene = true;
        } else if (flag == "--scene") {
            setSource(flag, CommandLine::Source::SceneFile);
            cli.sceneFile = value();
        } else if (flag == "--mesh") {
            setSource(flag, CommandLine::Source::MeshFile);
            cli.meshFile = value();
        } else if (flag == "--up") {
            meshOnly.push_back(flag);
            const std::string_view v = value();
            const std::optional<UpAxis> up = parseUpAxis(v);
            if (!up) throw UsageError("--up: expected y or z, got '" + std::string(v) + "'");
            cli.up = *up;
        } else if (flag == "--normals") {
            meshOnly.push_back(flag);
            const std::string_view v = value();
            const std::optional<bool> fileNormals = parseNormalsSource(v);
            if (!fileNormals) throw UsageError("--normals: expected computed or file, got '" + std::string(v) + "'");
            cli.fileNormals = *fileNormals;
        } else if (flag == "--crease") {
            stageOnly.push_back(flag);
            cli.creaseDegrees = float(parseInt(flag, value(), 0, 180));
        } else if (flag == "--model") {
            setSource(flag, CommandLine::Source::Model);
            cli.model = value();
            if (!isGenerator(cli.model))
                throw UsageError("--model: unknown model '" + cli.model + "' (expected ball, torus, cone, icosphere or plane)");
        } else if (flag == "--method" || flag == "--compare") {
            if (methodGiven) throw UsageError(std::string(flag) + ": give only one of --method and --compare");
            methodGiven = true;
            cli.compare = flag == "--compare";
            cli.methods = parseMethodList(flag, value());
            if (!cli.compare && cli.methods.size() != 1)
                throw UsageError("--method: one method only (use --compare for several)");
        } else if (flag == "--terminator" || flag == "--bend-reflections") {
            const std::string_view v = value();
            CommandLine::Terminator& setting = flag == "--terminator" ? cli.terminator : cli.bendReflections;
            if (v == "off") setting = CommandLine::Terminator::Off;
            else if (v == "on") setting = CommandLine::Terminator::On;
            else if (v == "both") setting = CommandLine::Terminator::Both;
            else throw UsageError(std::string(flag) + ": expected off, on or both, got '" + std::string(v) + "'");
        } else if (flag == "--shading") {
            const std::string_view v = value();
            if (v == "paper") cli.shading = ShadingMode::Paper;
            else if (v == "zebra") cli.shading = ShadingMode::Zebra;
            else if (v == "normals") cli.shading = ShadingMode::Normals;
            else throw UsageError("--shading: expected paper, zebra or normals, got '" + std::string(v) + "'");
        } else if (flag == "--no-bend-reflections") {
            cli.bendReflections = CommandLine::Terminator::Off;
        } else if (flag == "--view") {
            stageOnly.push_back(flag);
            const std::string_view v = value();
            if (v == "close") cli.closeUp = true;
            else if (v == "stage") cli.closeUp = false;
            else throw UsageError("--view: expected stage or close, got '" + std::string(v) + "'");
        } else if (flag == "--turn") {
            stageOnly.push_back(flag);
            cli.turnDegrees = float(parseInt(flag, value(), -360, 360));
        } else if (flag == "--size") {
            const std::string_view v = value();
            const std::size_t x = v.find('x');
            if (x == std::string_view::npos) throw UsageError("--size: expected WIDTHxHEIGHT, e.g. 800x600, got '" + std::string(v) + "'");
            cli.width = parseInt("--size (width)", v.substr(0, x), 1, 16384);
            cli.height = parseInt("--size (height)", v.substr(x + 1), 1, 16384);
        } else if (flag == "--out") {
            cli.out = value();
        } else if (flag == "--bounces") {
            cli.bounces = parseInt(flag, value(), 0, 16);
        } else if (flag == "--samples") {
            cli.samples = parseInt(flag, value(), 1, 16);
        } else if (flag == "--threads") {
            cli.threads = parseInt(flag, value(), 0, 1024);
        } else if (flag == "--columns") {
            cli.columns = parseInt(flag, value(), 1, 64);
        } else if (flag == "--quiet") {
            cli.progress = false;
        } else {
            throw UsageError("unknown flag '" + std::string(flag) + "'");
        }
    }
    if (!meshOnly.empty() && cli.source != CommandLine::Source::MeshFile)
        throw UsageError(std::string(meshOnly.front()) + ": only with --mesh (a scene file gives 'up' and 'normals' per object)");
    if (!stageOnly.empty() && cli.source != CommandLine::Source::MeshFile && cli.source != CommandLine::Source::Model)
        throw UsageError(std::string(stageOnly.front()) + ": only with --mesh or --model (a scene file gives 'crease' per object, and its own camera)");
    return cli;
}

std::string helpText() {
    return R"(bsn-render: ray traces coarse triangle meshes with smooth shading normals from bsnormal,
beside flat, Phong, PN and Loop-subdivision shading, with the seed paper's lighting model
(ambient + diffuse/d + specular/d per point light, hard shadows, mirror reflection).

Usage:
  bsn-render [--scene FILE | --model NAME | --mesh PATH] [--method M | --compare M1,M2,...]
             [--size WxH] [--out FILE.png] [other flags]

What to render (one of; default: the built-in scene, the paper's Ball, Monkey and Torus):
  --scene FILE          a scene file (format: docs/scene-format.md)
  --model NAME          one built-in model on the built-in stage (floor, two lights, camera):
                        ball (UV sphere 32x16), torus (48x12), cone (32), icosphere (80), plane
  --mesh PATH           one mesh file (OBJ, PLY, OFF or STL, read by bsnormal::loadMesh) on the
                        built-in stage, scaled to fit; with
    --up y|z              the file's up axis (default: z, the world's). Most OBJ files are y-up:
                          --up y turns the model upright, its front (+z) towards the camera
    --normals computed|file
                          computed: bsnormal computes the vertex normals from the positions, as
                          for the built-in models (default); file: the file's own normals
                          (subdiv:K computes them on the subdivided mesh either way)
  --crease DEGREES      with --mesh or --model: edges whose faces' normals differ by more than
                        this, 0..180, stay hard (default: 180, all smooth, as in the seed paper;
                        the cone's own 60)
  --print-default-scene print the built-in scene as a scene file and exit

How to shade (objects that name their own method in a scene file keep it):
  --method M            flat | phong | bspline | pn | cubic | subdiv:K   (default: bspline)
                          flat      the face normal: faceted
                          phong     interpolated vertex normals: continuous, not smooth
                          bspline   Phong plus bsnormal's cubic B-spline edge detail: smooth
                          pn        quadratic normals of PN triangles (Vlachos et al. 2001)
                          cubic     bsnormal's cubic field with fitted vertex Jacobians: smooth
                          subdiv:K  K rounds of Loop subdivision (OpenMesh), then phong
                                    (K in 1..5; each round has 4x the triangles)
  --compare M1,M2,...   render each method and write one labelled side-by-side picture
  --columns N           pictures per row with --compare (default: up to 4)
  --terminator off|on|both
                        shadow rays from the flat triangle (off) or from the smooth surface the
                        normals imply (on, Hanika 2021, via NormalField::shadowRayOrigin);
                        both: each method twice, side by side (default: on)
  --bounces N           mirror reflections per camera ray, 0..16 (default: the scene's, 1)
  --shading paper|zebra|normals
                        paper: the seed paper's lighting (default); zebra: reflection lines, a
                          striped environment seen in the mirror direction of the shading
                          normal (no lights, no shadows), whose lines bend where the normals
                          kink; normals: the shading normal in false colour, 0.5 (n + 1) as RGB
  --bend-reflections off|on|both
                        on: the view's mirror direction (reflection rays, highlights) is taken
                        about the shading normal bent by bsnormal::ensureValidReflection just
                        enough to stay above the flat triangle (default); off: about the shading
                        normal as it is, dropping reflection rays that would start into the
                        surface; both: each method twice, side by side
  --no-bend-reflections the same as --bend-reflections off
  --view stage|close    with --mesh or --model: the stage's camera (default) or a close-up of
                        the object's upper half, where single faces are large
  --turn DEGREES        with --mesh or --model: turn the object about the up axis after fitting
                        it, -360..360, counter-clockwise seen from above (default: 0)

Output:
  --size WxH            pixels of one picture (default: 800x600)
  --samples N           N x N rays per pixel on a regular grid, 1..16 (default: 1)
  --out FILE.png        where to write the PNG (default: bsn-render.png)
  --threads N           render threads, 0 = one per hardware thread (default: 0)
  --quiet               no progress bar on stderr
  --help, -h            this text

Standard output: one line per picture (method; triangles shaded by it, a floor that keeps its
own method not counted; memory of the normal fields; prepare, BVH and trace wall times; processor
time of all threads; rays traced by kind; camera rays that hit an object, of them those whose
mirror direction about the shading normal points below the flat triangle (mirror_below), and the
normals the bend changes (bent; counted with the bend off too)), then, as the last line,
"render_s=<seconds> peak_mb=<MiB>". render_s: wall time of preparing the geometry (subdivision,
normal fields, Embree BVH) and tracing, summed over the pictures, PNG writing excluded.
peak_mb: the process's peak resident memory (VmHWM). Errors go to stderr; exit status 1 for a
scene or mesh that cannot be used, 2 for a bad command line.

Example:
  bsn-render --compare flat,phong,bspline,subdiv:2 --size 480x360 --out comparison.png
)";
}

}  // namespace bsn_render
