#include "core/behaviour/speech_estimate.h"

#include <cctype>

namespace rehearse::core {

double EstimateSpeechDuration(std::string_view text, double words_per_minute) {
  int words = 0;
  double pauses_s = 0.0;
  double pending_pause_s = 0.0;
  bool in_word = false;
  for (const char c : text) {
    const bool word_char = std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '\'' ||
                           (static_cast<unsigned char>(c) & 0x80) != 0;
    if (word_char) {
      if (!in_word) {
        ++words;
        pauses_s += pending_pause_s;
        pending_pause_s = 0.0;
      }
      in_word = true;
      continue;
    }
    in_word = false;
    if (words == 0) continue;
    if (c == '.' || c == '!' || c == '?' || c == ';') {
      pending_pause_s = 0.25;
    } else if ((c == ',' || c == ':') && pending_pause_s < 0.12) {
      pending_pause_s = 0.12;
    }
  }
  if (words == 0 || !(words_per_minute > 0.0)) return 0.0;
  return words * 60.0 / words_per_minute + pauses_s;
}

}  // namespace rehearse::core
