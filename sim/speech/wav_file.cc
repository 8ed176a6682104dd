#include "sim/speech/wav_file.h"

#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "core/common/atomic_file.h"

namespace rehearse::sim {
namespace {

void PutU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutU16(std::string* out, uint16_t v) {
  out->push_back(static_cast<char>(v & 0xFF));
  out->push_back(static_cast<char>(v >> 8));
}
uint32_t GetU32(const std::string& in, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i)
    v |= static_cast<uint32_t>(static_cast<uint8_t>(in[at + i])) << (8 * i);
  return v;
}
uint16_t GetU16(const std::string& in, size_t at) {
  return static_cast<uint16_t>(static_cast<uint8_t>(in[at]) |
                               (static_cast<uint8_t>(in[at + 1]) << 8));
}

}  // namespace

std::string EncodeWav(const std::vector<int16_t>& samples, int sample_rate_hz) {
  if (sample_rate_hz <= 0) {
    throw std::invalid_argument("WAV sample rate must be positive, found " +
                                std::to_string(sample_rate_hz));
  }
  const uint64_t data_bytes = 2 * static_cast<uint64_t>(samples.size());
  if (data_bytes > std::numeric_limits<uint32_t>::max() - 36) {
    throw std::invalid_argument("WAV: too many samples for one file");
  }
  std::string out;
  out.reserve(44 + data_bytes);
  out += "RIFF";
  PutU32(&out, static_cast<uint32_t>(36 + data_bytes));
  out += "WAVEfmt ";
  PutU32(&out, 16);
  PutU16(&out, 1);  // PCM
  PutU16(&out, 1);  // mono
  PutU32(&out, static_cast<uint32_t>(sample_rate_hz));
  PutU32(&out, static_cast<uint32_t>(sample_rate_hz) * 2);  // byte rate
  PutU16(&out, 2);                                          // block align
  PutU16(&out, 16);                                         // bits per sample
  out += "data";
  PutU32(&out, static_cast<uint32_t>(data_bytes));
  for (int16_t s : samples) PutU16(&out, static_cast<uint16_t>(s));
  return out;
}

void WriteWav(const std::string& path, const std::vector<int16_t>& samples, int sample_rate_hz) {
  core::WriteFileAtomically(path, EncodeWav(samples, sample_rate_hz));
}

WavAudio ReadWav(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (bytes.size() < 12 || bytes.compare(0, 4, "RIFF") != 0 || bytes.compare(8, 4, "WAVE") != 0) {
    throw std::runtime_error(path + ": expected a RIFF/WAVE header, found something else");
  }
  WavAudio audio;
  bool have_format = false;
  size_t at = 12;
  while (at + 8 <= bytes.size()) {
    const std::string id = bytes.substr(at, 4);
    const uint32_t size = GetU32(bytes, at + 4);
    const size_t body = at + 8;
    if (body + size > bytes.size()) {
      throw std::runtime_error(path + ": chunk '" + id + "' at byte " + std::to_string(at) +
                               " declares " + std::to_string(size) + " bytes, only " +
                               std::to_string(bytes.size() - body) + " follow (truncated)");
    }
    if (id == "fmt ") {
      if (size < 16)
        throw std::runtime_error(path + ": fmt chunk of " + std::to_string(size) +
                                 " bytes, expected at least 16");
      const uint16_t format = GetU16(bytes, body);
      const uint16_t channels = GetU16(bytes, body + 2);
      const uint16_t bits = GetU16(bytes, body + 14);
      if (format != 1)
        throw std::runtime_error(path + ": expected PCM (format 1), found format " +
                                 std::to_string(format));
      if (channels != 1)
        throw std::runtime_error(path + ": expected 1 channel, found " + std::to_string(channels));
      if (bits != 16)
        throw std::runtime_error(path + ": expected 16 bits per sample, found " +
                                 std::to_string(bits));
      audio.sample_rate_hz = static_cast<int>(GetU32(bytes, body + 4));
      have_format = true;
    } else if (id == "data") {
      if (!have_format) throw std::runtime_error(path + ": data chunk before the fmt chunk");
      audio.samples.resize(size / 2);
      for (size_t i = 0; i < audio.samples.size(); ++i) {
        audio.samples[i] = static_cast<int16_t>(GetU16(bytes, body + 2 * i));
      }
      return audio;
    }
    at = body + size + (size & 1);  // chunks are padded to an even length
  }
  throw std::runtime_error(path + ": no data chunk");
}

}  // namespace rehearse::sim
