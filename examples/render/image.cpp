#include "image.hpp"

#include "font.hpp"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bsn_render {

void writePng(const Image& image, const std::filesystem::path& file) {
    std::vector<unsigned char> bytes(image.pixels.size() * 3);
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            bytes[3 * i + std::size_t(c)] =
                static_cast<unsigned char>(std::lround(255.f * std::clamp(image.pixels[i][c], 0.f, 1.f)));
    if (!stbi_write_png(file.string().c_str(), image.width, image.height, 3, bytes.data(), 3 * image.width))
        throw std::runtime_error(file.string() + ": cannot write the PNG file");
}

int labelScale(int height) { return std::clamp(height / 150, 1, 4); }

void drawLabel(Image& image, int x, int y, const std::string& text, int scale) {
    std::vector<std::string> lines(1);
    for (char c : text) {
        if (c == '\n') lines.emplace_back();
        else lines.back() += c;
    }
    std::size_t longest = 0;
    for (const std::string& line : lines) longest = std::max(longest, line.size());
    const int advance = (kGlyphWidth + 1) * scale, lineHeight = (kGlyphHeight + 2) * scale, pad = 2 * scale;

    auto blend = [&](int px, int py, const glm::vec3& colour, float alpha) {
        if (px < 0 || py < 0 || px >= image.width || py >= image.height) return;
        image.at(px, py) = (1.f - alpha) * image.at(px, py) + alpha * colour;
    };
    // A translucent box keeps the label readable on bright and dark pictures alike.
    const int boxWidth = int(longest) * advance + 2 * pad - scale, boxHeight = int(lines.size()) * lineHeight + 2 * pad - 2 * scale;
    for (int py = y; py < y + boxHeight; ++py)
        for (int px = x; px < x + boxWidth; ++px) blend(px, py, glm::vec3(0.f), 0.6f);

    for (std::size_t l = 0; l < lines.size(); ++l)
        for (std::size_t i = 0; i < lines[l].size(); ++i) {
            const auto& rows = glyph(lines[l][i]);
            const int gx = x + pad + int(i) * advance, gy = y + pad + int(l) * lineHeight;
            for (int r = 0; r < kGlyphHeight; ++r)
                for (int c = 0; c < kGlyphWidth; ++c)
                    if (rows[r] & (1u << (kGlyphWidth - 1 - c)))
                        for (int sy = 0; sy < scale; ++sy)
                            for (int sx = 0; sx < scale; ++sx) blend(gx + c * scale + sx, gy + r * scale + sy, glm::vec3(1.f), 1.f);
        }
}

Image sideBySide(std::span<const Image> panels, std::span<const std::string> labels, int columns) {
    if (panels.empty()) throw std::invalid_argument("sideBySide: no panels");
    const int w = panels.front().width, h = panels.front().height, gap = 2;
    columns = std::clamp(columns, 1, int(panels.size()));
    const int rows = (int(panels.size()) + columns - 1) / columns;
    Image out(columns * w + (columns - 1) * gap, rows * h + (rows - 1) * gap, glm::vec3(0.02f));
    for (std::size_t i = 0; i < panels.size(); ++i) {
        if (panels[i].width != w || panels[i].height != h) throw std::invalid_argument("sideBySide: panels differ in size");
        const int x0 = int(i) % columns * (w + gap), y0 = int(i) / columns * (h + gap);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) out.at(x0 + x, y0 + y) = panels[i].at(x, y);
        if (i < labels.size()) {
            const int scale = labelScale(h);
            drawLabel(out, x0 + 2 * scale, y0 + 2 * scale, labels[i], scale);
        }
    }
    return out;
}

}  // namespace bsn_render
