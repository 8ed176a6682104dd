#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rehearse::sim {

/// One phoneme as espeak-ng reports it, when its sound starts.
struct PhonemeEvent {
  /// espeak-ng's phoneme mnemonic ("h", "@", "oU", ...; "_" and "_:" are pauses).
  std::string phoneme;
  /// Start time from the beginning of the utterance (s) and the same instant as a sample
  /// offset into SpeechAudio::samples.
  double time_s = 0.0;
  int64_t sample = 0;
};

/// One word as espeak-ng reports it, when it starts.
struct WordEvent {
  /// Byte offset and length of the word in the synthesised text (UTF-8).
  int text_offset = 0;
  int text_length = 0;
  double time_s = 0.0;
  int64_t sample = 0;
};

/// An utterance synthesised in memory.
struct SpeechAudio {
  std::string text;
  /// espeak-ng's output rate (22050 Hz for its voices).
  int sample_rate_hz = 0;
  /// Mono 16-bit PCM.
  std::vector<int16_t> samples;
  /// In time order (non-decreasing).
  std::vector<PhonemeEvent> phonemes;
  std::vector<WordEvent> words;

  double duration_s() const {
    return sample_rate_hz > 0 ? static_cast<double>(samples.size()) / sample_rate_hz : 0.0;
  }
};

/// Voice settings for SynthesizeSpeech.
struct SpeechOptions {
  /// espeak-ng voice name, e.g. "en", "en-us", "de".
  std::string voice = "en";
  /// Speaking rate (words per minute, 80 … 450) and base pitch (0 … 100).
  int rate_wpm = 165;
  int pitch = 50;
};

/// Speaks `text` (UTF-8) with espeak-ng in synchronous mode into memory, with phoneme and word
/// events (phoneme times are those of espeakINITIALIZE_PHONEME_EVENTS). espeak-ng 1.51 keeps
/// pitch-flutter state from one utterance to the next, so within one process a repeated text
/// gives the same phonemes and nearly the same length but not bit-identical samples; the
/// samples depend only on the sequence of calls made in the process (no clock, no unseeded
/// randomness), so a run that says the same things in the same order replays exactly.
/// Thread-safe (calls are serialised: espeak-ng has one global
/// synthesiser). The first call initialises espeak-ng from its installed data
/// (espeak-ng-data; ESPEAK_DATA_PATH overrides where it is looked for).
/// Throws std::invalid_argument for options out of range and std::runtime_error when
/// espeak-ng cannot start, the voice is unknown, or synthesis fails.
SpeechAudio SynthesizeSpeech(const std::string& text, const SpeechOptions& options = {});

}  // namespace rehearse::sim
