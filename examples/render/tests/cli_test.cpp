#include "cli.hpp"

#include <catch2/catch.hpp>

using namespace bsn_render;
using Catch::Matchers::Contains;

namespace {

CommandLine parse(std::vector<const char*> args) {
    args.insert(args.begin(), "bsn-render");
    return parseCommandLine(int(args.size()), args.data());
}

}  // namespace

TEST_CASE("command line: defaults render the default scene with bspline", "[cli]") {
    const CommandLine cli = parse({});
    CHECK(cli.source == CommandLine::Source::DefaultScene);
    REQUIRE(cli.methods.size() == 1);
    CHECK(cli.methods[0].name() == "bspline");
    CHECK(cli.terminator == CommandLine::Terminator::On);
    CHECK(!cli.bounces);
    CHECK(cli.shading == ShadingMode::Paper);
    CHECK(cli.bendReflections == CommandLine::Terminator::On);
    CHECK(!cli.closeUp);
    CHECK(cli.turnDegrees == 0.f);
}

TEST_CASE("command line: every flag is read", "[cli]") {
    const CommandLine cli = parse({"--model", "torus", "--compare", "flat,subdiv:2,pn", "--size", "640x360", "--out", "x.png",
                                   "--terminator", "both", "--bounces", "0", "--samples", "2", "--threads", "3",
                                   "--columns", "1", "--quiet"});
    CHECK(cli.source == CommandLine::Source::Model);
    CHECK(cli.model == "torus");
    CHECK(cli.compare);
    REQUIRE(cli.methods.size() == 3);
    CHECK(cli.methods[1].subdivisions == 2);
    CHECK(cli.width == 640);
    CHECK(cli.height == 360);
    CHECK(cli.out == "x.png");
    CHECK(cli.terminator == CommandLine::Terminator::Both);
    CHECK(cli.bounces == 0);
    CHECK(cli.samples == 2);
    CHECK(cli.threads == 3);
    CHECK(cli.columns == 1);
    CHECK(!cli.progress);
    CHECK(parse({"--scene", "a.scene"}).sceneFile == "a.scene");
    CHECK(parse({"--mesh", "m.obj"}).source == CommandLine::Source::MeshFile);
    const CommandLine mesh = parse({"--mesh", "m.obj", "--up", "y", "--normals", "file", "--crease", "40"});
    CHECK(mesh.meshFile == "m.obj");
    CHECK(mesh.up == UpAxis::Y);
    CHECK(mesh.fileNormals);
    CHECK(mesh.creaseDegrees == 40.f);
    CHECK(parse({"--model", "cone", "--crease", "180"}).creaseDegrees == 180.f);
    CHECK(!parse({"--model", "cone"}).creaseDegrees);
    CHECK(parse({"--help"}).help);
    CHECK(parse({"--shading", "zebra"}).shading == ShadingMode::Zebra);
    CHECK(parse({"--shading", "normals"}).shading == ShadingMode::Normals);
    CHECK(parse({"--shading", "paper"}).shading == ShadingMode::Paper);
    CHECK(parse({"--no-bend-reflections"}).bendReflections == CommandLine::Terminator::Off);
    CHECK(parse({"--bend-reflections", "both"}).bendReflections == CommandLine::Terminator::Both);
    CHECK(parse({"--bend-reflections", "off"}).bendReflections == CommandLine::Terminator::Off);
    const CommandLine close = parse({"--model", "ball", "--view", "close", "--turn", "-45"});
    CHECK(close.closeUp);
    CHECK(close.turnDegrees == -45.f);
    CHECK(!parse({"--mesh", "m.obj", "--view", "stage"}).closeUp);
}

TEST_CASE("command line: bad flags say what is wrong", "[cli][bad input]") {
    CHECK_THROWS_WITH(parse({"--size", "640"}), Contains("--size: expected WIDTHxHEIGHT"));
    CHECK_THROWS_WITH(parse({"--size", "0x10"}), Contains("1..16384"));
    CHECK_THROWS_WITH(parse({"--method", "gouraud"}), Contains("--method: unknown method 'gouraud'"));
    CHECK_THROWS_WITH(parse({"--method", "flat,phong"}), Contains("use --compare"));
    CHECK_THROWS_WITH(parse({"--bend-reflections", "yes"}), Contains("--bend-reflections: expected off, on or both"));
    CHECK_THROWS_WITH(parse({"--shading", "gouraud"}), Contains("--shading: expected paper, zebra or normals"));
    CHECK_THROWS_WITH(parse({"--model", "ball", "--view", "near"}), Contains("--view: expected stage or close"));
    CHECK_THROWS_WITH(parse({"--view", "close"}), Contains("--view: only with --mesh or --model"));
    CHECK_THROWS_WITH(parse({"--turn", "30"}), Contains("--turn: only with --mesh or --model"));
    CHECK_THROWS_WITH(parse({"--model", "ball", "--turn", "400"}), Contains("-360..360"));
    CHECK_THROWS_WITH(parse({"--method", "flat", "--compare", "pn"}), Contains("only one of --method and --compare"));
    CHECK_THROWS_WITH(parse({"--scene", "a", "--model", "ball"}), Contains("only one of --scene, --model and --mesh"));
    CHECK_THROWS_WITH(parse({"--model", "teapot"}), Contains("unknown model 'teapot'"));
    CHECK_THROWS_WITH(parse({"--terminator", "yes"}), Contains("expected off, on or both"));
    CHECK_THROWS_WITH(parse({"--out"}), Contains("--out: missing its value"));
    CHECK_THROWS_WITH(parse({"--frobnicate"}), Contains("unknown flag '--frobnicate'"));
    CHECK_THROWS_AS(parse({"--bounces", "-1"}), UsageError);
    CHECK_THROWS_WITH(parse({"--mesh", "m.obj", "--up", "x"}), Contains("--up: expected y or z, got 'x'"));
    CHECK_THROWS_WITH(parse({"--mesh", "m.obj", "--normals", "vertex"}), Contains("expected computed or file"));
    CHECK_THROWS_WITH(parse({"--model", "ball", "--up", "y"}), Contains("--up: only with --mesh"));
    CHECK_THROWS_WITH(parse({"--scene", "a.scene", "--crease", "30"}), Contains("--crease: only with --mesh or --model"));
    CHECK_THROWS_WITH(parse({"--mesh", "m.obj", "--crease", "200"}), Contains("--crease"));
}

TEST_CASE("command line: --help explains every flag", "[cli]") {
    const std::string help = helpText();
    for (const char* flag : {"--scene", "--model", "--mesh", "--print-default-scene", "--method", "--compare", "--columns",
                             "--terminator", "--bounces", "--shading", "--bend-reflections", "--no-bend-reflections", "--view", "--turn", "--size", "--up", "--normals", "--crease", "--samples", "--out", "--threads", "--quiet", "--help",
                             "render_s=", "peak_mb="})
        CHECK_THAT(help, Contains(flag));
}
