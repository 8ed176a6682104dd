#include "sim/speech/speech_synth.h"

#include <espeak-ng/speak_lib.h>

#include <cstring>
#include <mutex>
#include <stdexcept>

namespace rehearse::sim {
namespace {

std::mutex& EspeakMutex() {
  static std::mutex mutex;
  return mutex;
}

// Where the callback puts what espeak-ng produces; set only while the mutex is held.
SpeechAudio* g_current = nullptr;

int OnSynth(short* wav, int num_samples, espeak_EVENT* events) {
  SpeechAudio* out = g_current;
  if (out == nullptr) return 1;
  const double rate = out->sample_rate_hz;
  for (espeak_EVENT* e = events; e != nullptr && e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    if (e->type == espeakEVENT_PHONEME) {
      PhonemeEvent phoneme;
      phoneme.phoneme.assign(e->id.string, strnlen(e->id.string, sizeof(e->id.string)));
      phoneme.sample = e->sample;
      phoneme.time_s = e->sample / rate;
      out->phonemes.push_back(std::move(phoneme));
    } else if (e->type == espeakEVENT_WORD) {
      WordEvent word;
      // espeak-ng counts text positions from 1.
      word.text_offset = e->text_position - 1;
      word.text_length = e->length;
      word.sample = e->sample;
      word.time_s = e->sample / rate;
      out->words.push_back(word);
    }
  }
  if (wav != nullptr && num_samples > 0)
    out->samples.insert(out->samples.end(), wav, wav + num_samples);
  return 0;
}

// Initialises espeak-ng once per process; returns its sample rate.
int InitializeEspeak() {
  static int sample_rate = 0;
  if (sample_rate > 0) return sample_rate;
  const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                     espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) {
    throw std::runtime_error(
        "espeak-ng could not start: its voice data was not found (install espeak-ng-data, "
        "which libespeak-ng-dev pulls in, or set ESPEAK_DATA_PATH)");
  }
  espeak_SetSynthCallback(OnSynth);
  sample_rate = rate;
  return sample_rate;
}

}  // namespace

SpeechAudio SynthesizeSpeech(const std::string& text, const SpeechOptions& options) {
  if (options.rate_wpm < 80 || options.rate_wpm > 450) {
    throw std::invalid_argument("speech rate " + std::to_string(options.rate_wpm) +
                                " words/min: expected 80 .. 450");
  }
  if (options.pitch < 0 || options.pitch > 100) {
    throw std::invalid_argument("speech pitch " + std::to_string(options.pitch) +
                                ": expected 0 .. 100");
  }
  std::lock_guard<std::mutex> lock(EspeakMutex());
  SpeechAudio audio;
  audio.text = text;
  audio.sample_rate_hz = InitializeEspeak();
  if (espeak_SetVoiceByName(options.voice.c_str()) != EE_OK) {
    throw std::runtime_error("espeak-ng has no voice '" + options.voice +
                             "' (try en, en-us, de, fr, ...)");
  }
  espeak_SetParameter(espeakRATE, options.rate_wpm, 0);
  espeak_SetParameter(espeakPITCH, options.pitch, 0);
  if (text.empty()) return audio;
  g_current = &audio;
  const espeak_ERROR error = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                          espeakCHARS_UTF8, nullptr, nullptr);
  // In synchronous mode espeak_Synth returns when all audio has been delivered; no
  // end-of-message event comes, so the return of espeak_Synchronize is the end.
  espeak_Synchronize();
  g_current = nullptr;
  if (error != EE_OK) {
    throw std::runtime_error("espeak-ng could not synthesise the text (error " +
                             std::to_string(static_cast<int>(error)) + ")");
  }
  return audio;
}

}  // namespace rehearse::sim
