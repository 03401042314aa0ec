#include "font.hpp"
#include "image.hpp"

#include <catch2/catch.hpp>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include <cmath>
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
}

TEST_CASE("drawLabel: a label over the border keeps, inside the image, exactly the pixels of the whole label", "[image]") {
    // "WWWW" at scale 3: pad 6, advance 18; the box is 4 * 18 + 2 * 6 - 3 = 81 wide and 27 + 2 * 6 - 6 = 33 high.
    const int boxWidth = 81, boxHeight = 33;
    const glm::vec3 red(1.f, 0.f, 0.f), white(1.f);
    auto isDarkened = [](glm::vec3 p) { return std::abs(p.x - 0.4f) < 1e-6f && p.y == 0.f && p.z == 0.f; };  // red, 60% black
    Image whole(120, 60, red);  // the label unclipped, to compare with
    drawLabel(whole, 20, 20, "WWWW", 3);

    struct Count {
        int unchanged = 0, white = 0, darkened = 0, other = 0, unlikeWhole = 0;
    };
    auto draw = [&](int x0, int y0, Image& clipped) {
        clipped = Image(40, 20, red);
        drawLabel(clipped, x0, y0, "WWWW", 3);
        Count n;
        for (int y = 0; y < clipped.height; ++y)
            for (int x = 0; x < clipped.width; ++x) {
                const glm::vec3 p = clipped.at(x, y);
                const bool inBox = x >= x0 && x < x0 + boxWidth && y >= y0 && y < y0 + boxHeight;
                if (!inBox) {
                    n.unchanged += p == red;
                    n.other += p != red;
                    continue;
                }
                n.unlikeWhole += p != whole.at(x - x0 + 20, y - y0 + 20);
                if (p == white) ++n.white;
                else if (isDarkened(p)) ++n.darkened;
                else ++n.other;
            }
        return n;
    };

    SECTION("past the right and bottom borders: only the box's top-left 5x5 corner is inside, no glyph pixel") {
        Image clipped;
        const Count n = draw(35, 15, clipped);
        CHECK(n.darkened == 25);
        CHECK(n.white == 0);  // the first glyph starts at (41, 21)
        CHECK(n.unchanged == 40 * 20 - 25);
        CHECK(n.other == 0);
        CHECK(n.unlikeWhole == 0);
        CHECK(clipped.at(34, 15) == red);  // just left of the box
        CHECK(clipped.at(35, 14) == red);  // just above it
        CHECK(isDarkened(clipped.at(39, 19)));
    }
    SECTION("before the left and top borders: the box covers rows 0..17, glyphs cut on both sides") {
        Image clipped;
        const Count n = draw(-30, -15, clipped);
        CHECK(n.unchanged == 2 * 40);  // rows 18 and 19, below the box
        CHECK(n.white > 0);
        CHECK(n.darkened > 0);
        CHECK(n.white + n.darkened == 18 * 40);
        CHECK(n.other == 0);
        CHECK(n.unlikeWhole == 0);
        // The second W starts at x = -6, its rows at y = -9 + 3 * row: its middle stroke (column 2, rows 3..5) at
        // x 0..2, y 0..8; the fourth W at x = 30, its bottom row's second stroke (column 3) at x 39..41, y 9..11.
        CHECK(clipped.at(0, 0) == white);
        CHECK(isDarkened(clipped.at(3, 0)));
        CHECK(clipped.at(39, 9) == white);
        CHECK(isDarkened(clipped.at(39, 17)));  // the box's last row
        CHECK(clipped.at(0, 18) == red);
    }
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
