#pragma once
// The speech tests' one engine (espeak-ng's voice data loaded once per test binary): every test
// that speaks needs the voice, and a missing one fails them at once with the engine's reason.

#include <gtest/gtest.h>

#include <cstdlib>

#include "speech/speech_engine.hpp"

namespace tandem::test {

inline const speech::SpeechEngine& speechEngine() {
  static const speech::SpeechEngine e = [] {
    auto r = speech::SpeechEngine::open({});
    if (!r) {
      ADD_FAILURE() << r.error().message;
      std::abort();
    }
    return *r;
  }();
  return e;
}

}  // namespace tandem::test
