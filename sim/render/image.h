#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace rehearse::sim {

/// An 8-bit RGBA picture, rows top to bottom, pixels left to right, 4 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  /// width × height × 4 bytes: R, G, B, A of pixel (x, y) at 4 · (y · width + x).
  std::vector<uint8_t> rgba;

  /// An image of the given size filled with one colour.
  static Image Filled(int width, int height, std::array<uint8_t, 4> colour);

  /// R, G, B, A of pixel (x, y); (0, 0) is the top-left corner. Aborts outside the image.
  std::array<uint8_t, 4> Pixel(int x, int y) const;
  /// Sets pixel (x, y); ignored outside the image (text and boxes clip at the border).
  void SetPixel(int x, int y, std::array<uint8_t, 4> colour);
  /// Blends `colour` over pixel (x, y) with opacity `alpha` in [0, 1]; ignored outside.
  void BlendPixel(int x, int y, std::array<uint8_t, 3> colour, double alpha);

  /// 64-bit FNV-1a hash of the size and every byte: equal pictures hash equal, and a single
  /// changed byte changes the hash. Used by tests and reports to compare frames exactly.
  uint64_t Hash() const;
};

}  // namespace rehearse::sim
