#include "sim/render/image.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace rehearse::sim {

Image Image::Filled(int width, int height, std::array<uint8_t, 4> colour) {
  assert(width >= 0 && height >= 0);
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
  for (size_t i = 0; i < image.rgba.size(); i += 4) {
    for (size_t c = 0; c < 4; ++c) image.rgba[i + c] = colour[c];
  }
  return image;
}

std::array<uint8_t, 4> Image::Pixel(int x, int y) const {
  assert(x >= 0 && x < width && y >= 0 && y < height);
  const size_t i =
      4 * (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x));
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

void Image::SetPixel(int x, int y, std::array<uint8_t, 4> colour) {
  if (x < 0 || x >= width || y < 0 || y >= height) return;
  const size_t i =
      4 * (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x));
  for (size_t c = 0; c < 4; ++c) rgba[i + c] = colour[c];
}

void Image::BlendPixel(int x, int y, std::array<uint8_t, 3> colour, double alpha) {
  if (x < 0 || x >= width || y < 0 || y >= height) return;
  const size_t i =
      4 * (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x));
  // Fixed point (alpha in 1/256 steps): exact enough for overlays, and cheap per pixel.
  const int a = static_cast<int>(std::lround(std::clamp(alpha, 0.0, 1.0) * 256));
  for (size_t c = 0; c < 3; ++c) {
    rgba[i + c] = static_cast<uint8_t>(((256 - a) * rgba[i + c] + a * colour[c] + 128) >> 8);
  }
}

uint64_t Image::Hash() const {
  uint64_t hash = 14695981039346656037ull;
  const auto mix = [&hash](uint8_t byte) {
    hash ^= byte;
    hash *= 1099511628211ull;
  };
  for (int shift = 0; shift < 32; shift += 8) {
    mix(static_cast<uint8_t>(static_cast<uint32_t>(width) >> shift));
    mix(static_cast<uint8_t>(static_cast<uint32_t>(height) >> shift));
  }
  for (uint8_t byte : rgba) mix(byte);
  return hash;
}

}  // namespace rehearse::sim
