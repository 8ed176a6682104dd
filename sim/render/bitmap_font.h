#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sim/render/image.h"

namespace rehearse::sim {

/// Glyph size of the built-in 5×7 bitmap font (pixels at scale 1). Each character cell is
/// one pixel wider and two taller, so text has a gap between letters and lines.
inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kCellWidth = kGlyphWidth + 1;
inline constexpr int kCellHeight = kGlyphHeight + 2;

/// Rows of the glyph for `c`, top first; bit 4 of a row is its leftmost pixel. Printable ASCII
/// (32–126) has its own glyph; every other byte (including UTF-8 continuation bytes) shows '?'.
std::array<uint8_t, kGlyphHeight> Glyph(char c);

/// Width in pixels of `text` drawn on one line at `scale` (no trailing gap).
int TextWidth(std::string_view text, int scale);

/// Draws `text` on one line with its top-left corner at (x, y), each font pixel a
/// `scale` × `scale` square of `colour`. Clips at the image border.
void DrawText(Image* image, int x, int y, std::string_view text, int scale,
              std::array<uint8_t, 3> colour);

/// Blends a filled rectangle (x, y, width, height) of `colour` at opacity `alpha` over the
/// image; clips at the border.
void FillRect(Image* image, int x, int y, int width, int height, std::array<uint8_t, 3> colour,
              double alpha);

/// Splits `text` into lines of at most `max_chars` characters, breaking at spaces where
/// possible (a longer word is cut). Line breaks in the text start a new line.
std::vector<std::string> WrapText(std::string_view text, int max_chars);

}  // namespace rehearse::sim
