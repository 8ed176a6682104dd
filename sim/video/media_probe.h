#pragma once

#include <string>
#include <vector>

#include "sim/render/image.h"

namespace rehearse::sim {

/// What a media file holds, read back through libavformat (every packet is read, so counts
/// are exact rather than taken from the container header).
struct MediaInfo {
  std::string container;
  /// First video stream; video_frames == 0 when there is none.
  std::string video_codec;
  int width = 0;
  int height = 0;
  int video_frames = 0;
  double fps = 0.0;
  /// First audio stream; has_audio false when there is none.
  bool has_audio = false;
  std::string audio_codec;
  int audio_sample_rate_hz = 0;
  int audio_channels = 0;
  /// Audio samples played (packet durations, minus the encoder's priming samples) / rate.
  double audio_duration_s = 0.0;
};

/// Opens and reads the whole file. Throws std::runtime_error naming the file when it cannot
/// be opened or parsed.
MediaInfo ProbeMedia(const std::string& path);

/// Decodes up to `max_frames` frames of the first video stream into RGBA images, in
/// presentation order. Throws std::runtime_error naming the file on failure.
std::vector<Image> DecodeVideoFrames(const std::string& path, int max_frames);

}  // namespace rehearse::sim
