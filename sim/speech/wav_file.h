#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rehearse::sim {

/// Mono 16-bit PCM read from a WAV file.
struct WavAudio {
  int sample_rate_hz = 0;
  std::vector<int16_t> samples;
};

/// The bytes of a canonical 44-byte-header RIFF/WAVE file: PCM (format 1), one channel,
/// 16 bits, little-endian samples.
std::string EncodeWav(const std::vector<int16_t>& samples, int sample_rate_hz);

/// Writes EncodeWav(...) to `path` atomically. Throws std::runtime_error naming the path when
/// it cannot be written, std::invalid_argument for a non-positive rate.
void WriteWav(const std::string& path, const std::vector<int16_t>& samples, int sample_rate_hz);

/// Reads a mono 16-bit PCM WAV (chunks other than `fmt ` and `data` are skipped). Throws
/// std::runtime_error "PATH: ..." naming what was expected and what was found (not RIFF/WAVE,
/// not PCM, not mono, not 16-bit, truncated).
WavAudio ReadWav(const std::string& path);

}  // namespace rehearse::sim
