// Internal: the built-in bitmap font of the scene pictures (see render_font.cpp).
#pragma once
#include <array>
#include <cstdint>
#include <string>

namespace domus::font {

constexpr int kGlyphW = 5;   // glyph width [font pixels]
constexpr int kGlyphH = 7;   // glyph height [font pixels]
constexpr int kAdvance = 6;  // distance between the left edges of two characters [font pixels]

// Row r (0 = top) of a glyph; bit (kGlyphW - 1 - col) is set where column col has ink.
using Glyph = std::array<std::uint8_t, kGlyphH>;

// The glyph of c; a hollow box for characters the font lacks, blank for ' '.
const Glyph& glyph(char c);

// Width of text drawn at the given integer scale [image pixels].
int text_width(const std::string& text, int scale);

}  // namespace domus::font
