#include "font.hpp"
#include "image.hpp"

#include <catch2/catch.hpp>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include <filesystem>
#include <memory>

using namespace bsn_render;

namespace {

struct Decoded {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
};

Decoded readPng(const std::filesystem::path& file) {
    Decoded d;
    int channels = 0;
    std::unique_ptr<unsigned char, void (*)(void*)> data(stbi_load(file.string().c_str(), &d.width, &d.height, &channels, 3),
                                                          stbi_image_free);
    REQUIRE(data);
    d.rgb.assign(data.get(), data.get() + std::size_t(d.width) * std::size_t(d.height) * 3);
    return d;
}

}  // namespace

TEST_CASE("writePng: intensities are clipped to [0, 1] and written as 8-bit values", "[image]") {
    Image image(3, 2, glm::vec3(0.f));
    image.at(0, 0) = {1.f, 0.5f, 0.f};
    image.at(1, 0) = {2.f, -1.f, 0.2f};
    image.at(2, 1) = {0.25f, 0.75f, 1.f};
    const std::filesystem::path file = std::filesystem::temp_directory_path() / "bsn_render_image_test.png";
    writePng(image, file);
    const Decoded d = readPng(file);
    std::filesystem::remove(file);
    REQUIRE(d.width == 3);
    REQUIRE(d.height == 2);
    auto px = [&](int x, int y, int c) { return int(d.rgb[std::size_t(3 * (y * 3 + x) + c)]); };
    CHECK(px(0, 0, 0) == 255);
    CHECK(px(0, 0, 1) == 128);
    CHECK(px(0, 0, 2) == 0);
    CHECK(px(1, 0, 0) == 255);
    CHECK(px(1, 0, 1) == 0);
    CHECK(px(1, 0, 2) == 51);
    CHECK(px(2, 1, 0) == 64);
    CHECK(px(2, 1, 1) == 191);
    CHECK(px(0, 1, 0) == 0);
}

TEST_CASE("writePng: an unwritable path is an error naming it", "[image][bad input]") {
    CHECK_THROWS_WITH(writePng(Image(2, 2), "/nonexistent-dir/x.png"), Catch::Matchers::Contains("/nonexistent-dir/x.png"));
}

TEST_CASE("font: lower case uses the upper-case glyphs, unknown characters a box", "[image]") {
    CHECK(glyph('a') == glyph('A'));
    CHECK(glyph(' ') == std::array<std::uint8_t, kGlyphHeight>{});
    CHECK(glyph('~') == glyph('\x7f'));
    CHECK(glyph('~')[0] == 0x1f);
    CHECK(glyph('I')[1] == 0x04);  // "  #  "
}

TEST_CASE("drawLabel: glyph pixels are white, scaled, inside a darkened box", "[image]") {
    Image image(40, 20, glm::vec3(1.f, 0.f, 0.f));
    drawLabel(image, 0, 0, "I", 2);
    // pad = 2 * scale = 4; the I's stem (column 2 of 5) at rows 1..5 covers x 8..9, y 6..15.
    CHECK(image.at(8, 6) == glm::vec3(1.f));
    CHECK(image.at(9, 15) == glm::vec3(1.f));
    CHECK(image.at(10, 8).x == Approx(0.4f));  // in the box, not in the glyph: red darkened by 60%
    CHECK(image.at(39, 19) == glm::vec3(1.f, 0.f, 0.f));  // outside the box
    drawLabel(image, 35, 15, "WWWW", 3);  // clipped at the border without a crash
}

TEST_CASE("sideBySide: panels in a grid with 2-pixel gaps and labels", "[image]") {
    std::vector<Image> panels{Image(10, 8, glm::vec3(0.1f)), Image(10, 8, glm::vec3(0.2f)), Image(10, 8, glm::vec3(0.3f))};
    const Image grid = sideBySide(panels, std::vector<std::string>{}, 2);
    CHECK(grid.width == 22);
    CHECK(grid.height == 18);
    CHECK(grid.at(9, 7) == glm::vec3(0.1f));
    CHECK(grid.at(12, 0) == glm::vec3(0.2f));
    CHECK(grid.at(0, 10) == glm::vec3(0.3f));
    CHECK(grid.at(10, 0) != glm::vec3(0.1f));  // the gap
    panels.emplace_back(5, 5);
    CHECK_THROWS(sideBySide(panels, std::vector<std::string>{}, 2));
}
