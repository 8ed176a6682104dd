#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/render/image.h"

namespace rehearse::sim {

/// The image as a PNG file (8-bit RGBA, encoded by FFmpeg's PNG encoder: lossless, so a
/// decoded PNG gives back the image's bytes). Throws std::runtime_error when the encoder is
/// missing or fails, std::invalid_argument for an empty image.
std::vector<uint8_t> EncodePng(const Image& image);

/// Writes EncodePng(image) to `path` atomically (temporary file, then rename). Throws
/// std::runtime_error naming the path when it cannot be written.
void WritePng(const Image& image, const std::string& path);

/// Reads a PNG (any pixel format FFmpeg decodes; converted to RGBA). Throws
/// std::runtime_error naming the file when it cannot be read or decoded. Used to check
/// stills and by tests.
Image ReadPng(const std::string& path);

}  // namespace rehearse::sim
