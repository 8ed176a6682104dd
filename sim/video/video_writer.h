#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/render/image.h"

namespace rehearse::sim {

/// Mono 16-bit PCM audio.
struct AudioClip {
  int sample_rate_hz = 22050;
  std::vector<int16_t> samples;

  double duration_s() const {
    return sample_rate_hz > 0 ? static_cast<double>(samples.size()) / sample_rate_hz : 0.0;
  }
};

/// How a VideoWriter encodes.
struct VideoOptions {
  /// Frame size (pixels); both even (yuv420p halves the colour planes), at most 8192.
  int width = 640;
  int height = 480;
  /// Frames per second, in (0, 240].
  double fps = 30.0;
  /// libx264 preset (ultrafast … veryslow) and constant rate factor (0 lossless … 51).
  std::string preset = "veryfast";
  int crf = 20;
  /// Optional speech track, encoded as AAC (mono; resampled to 48 kHz only when AAC does not
  /// support the clip's rate). Sample s plays at s / sample_rate_hz seconds, frame k at
  /// k / fps: both start at 0, so they stay in sync.
  std::optional<AudioClip> audio;
  /// Audio bit rate (bit/s).
  int audio_bit_rate = 96000;
};

/// Writes an H.264 (libx264, yuv420p) MP4 frame by frame, with an optional AAC audio track,
/// through libavformat/libavcodec/libswscale/libswresample. The file is written under a
/// temporary name beside `path` and renamed into place by Finish(), so a half-written video
/// never appears under its final name; a writer destroyed without Finish() removes it.
class VideoWriter {
 public:
  /// Opens the encoders and the temporary output file. Throws std::invalid_argument for bad
  /// options, std::runtime_error naming the path when a codec or the file cannot be opened.
  VideoWriter(const std::string& path, const VideoOptions& options);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Encodes the next frame (shown from frame_index / fps seconds on) and the audio up to the
  /// end of it. The image must have the options' size (else std::invalid_argument). Throws
  /// std::runtime_error on an encoder or write failure, or after Finish().
  void WriteFrame(const Image& frame);

  /// Encodes the rest of the audio (audio longer than the frames keeps playing over the last
  /// frame), flushes both encoders, writes the MP4 index and renames the file into place.
  /// Throws std::runtime_error on failure. Further calls do nothing.
  void Finish();

  /// Frames written so far.
  int frames_written() const;
  /// The final path.
  const std::string& path() const;
  /// The options the writer was opened with.
  const VideoOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rehearse::sim
