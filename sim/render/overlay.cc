#include "sim/render/overlay.h"

#include <algorithm>
#include <cassert>
#include <cstdio>
#include <vector>

#include "sim/render/bitmap_font.h"

namespace rehearse::sim {
namespace {

constexpr std::array<uint8_t, 3> kWhite{255, 255, 255};
constexpr std::array<uint8_t, 3> kBlack{0, 0, 0};
constexpr std::array<uint8_t, 3> kRed{235, 40, 40};

// Text on a translucent dark box with `pad` pixels of margin.
void DrawLabel(Image* image, int x, int y, const std::string& text, int scale,
               std::array<uint8_t, 3> colour) {
  const int pad = 2 * scale;
  FillRect(image, x - pad, y - pad, TextWidth(text, scale) + 2 * pad,
           kGlyphHeight * scale + 2 * pad, kBlack, 0.55);
  DrawText(image, x, y, text, scale, colour);
}

}  // namespace

int OverlayScale(int image_height) { return std::max(1, (image_height + 120) / 240); }

void DrawOverlay(const FrameOverlay& overlay, Image* image) {
  assert(image != nullptr);
  const int scale = OverlayScale(image->height);
  const int margin = 4 * scale;
  if (overlay.time_s) {
    char text[32];
    std::snprintf(text, sizeof(text), "t %.2f s", *overlay.time_s);
    DrawLabel(image, margin, margin, text, scale, kWhite);
  }
  if (!overlay.verdict.empty()) {
    const int width = TextWidth(overlay.verdict, scale);
    DrawLabel(image, std::max(margin, image->width - margin - width), margin, overlay.verdict,
              scale, kRed);
  }
  if (!overlay.subtitle.empty()) {
    const int max_chars = std::max(1, (image->width - 2 * margin) / (kCellWidth * scale));
    const std::vector<std::string> lines = WrapText(overlay.subtitle, max_chars);
    const int line_height = kCellHeight * scale;
    const int band_height = static_cast<int>(lines.size()) * line_height + 2 * scale;
    const int band_top = image->height - margin - band_height;
    FillRect(image, 0, band_top, image->width, band_height, kBlack, 0.55);
    for (size_t i = 0; i < lines.size(); ++i) {
      const int width = TextWidth(lines[i], scale);
      DrawText(image, (image->width - width) / 2,
               band_top + 2 * scale + static_cast<int>(i) * line_height, lines[i], scale, kWhite);
    }
  }
}

}  // namespace rehearse::sim
