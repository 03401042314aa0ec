#pragma once
// Rendered pictures: a float RGB image, PNG output, labels and side-by-side panels.

#include <glm/vec3.hpp>

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace bsn_render {

/// Intensities per pixel, row by row from the top; 1 is full white (more is clipped on output).
struct Image {
    int width = 0, height = 0;
    std::vector<glm::vec3> pixels;

    Image() = default;
    Image(int w, int h, const glm::vec3& fill = glm::vec3(0.f)) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h), fill) {}
    glm::vec3& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    const glm::vec3& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

/// 8-bit RGB PNG without gamma encoding: each intensity is clipped to [0, 1] and written as is, the seed paper's
/// direct mapping of intensity to pixel value. Throws std::runtime_error when it cannot write.
void writePng(const Image& image, const std::filesystem::path& file);

/// Writes `text` with its top-left corner at (x, y) in white on a dark box, each font pixel
/// `scale` x `scale` image pixels; what falls outside the image is clipped.
void drawLabel(Image& image, int x, int y, const std::string& text, int scale);

/// Label scale that keeps text legible without covering much of a panel `height` pixels high.
int labelScale(int height);

/// The panels (all of one size) in a grid of `columns`, left to right then top to bottom, each
/// with its label (one line per '\n') in its top-left corner, 2-pixel dark lines between them.
Image sideBySide(std::span<const Image> panels, std::span<const std::string> labels, int columns);

}  // namespace bsn_render
