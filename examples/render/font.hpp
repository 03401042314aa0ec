#pragma once
// A tiny 5x7 bitmap font for picture labels: upper-case letters, digits and a little punctuation.

#include <array>
#include <cstdint>

namespace bsn_render {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7;

/// Rows of the glyph of `c`, top to bottom; bit 4 of a row is its leftmost pixel. Lower-case
/// letters get the upper-case glyph; characters without a glyph get an empty box.
const std::array<std::uint8_t, kGlyphHeight>& glyph(char c);

}  // namespace bsn_render
