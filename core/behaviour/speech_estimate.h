#pragma once

#include <string_view>

namespace rehearse::core {

/// Estimated time to say `text` aloud (s): words × 60 / `words_per_minute`, plus 0.25 s after
/// each sentence end (. ! ? ;) and 0.12 s after each comma or colon, none after the last
/// word. 0 for text without words. Used for a turn's speech length until the synthesiser gives
/// the real one, and for the user's line.
double EstimateSpeechDuration(std::string_view text, double words_per_minute = 175.0);

}  // namespace rehearse::core
