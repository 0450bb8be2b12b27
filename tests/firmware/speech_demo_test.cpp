// `tandem demo --audio-out` end to end (whole sessions, thousands of frames): the mistake's track
// has speech for every cue and nothing between, a correct performer's track is silent, and the
// command writes the track and lists the cues in summary.json.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "demo/demo_run.hpp"
#include "kiosk_harness.hpp"
#include "run_command.hpp"
#include "speech/wav_file.hpp"

namespace tandem::speech {
namespace {

double rms(std::span<const std::int16_t> s) {
  if (s.empty()) return 0;
  double sum = 0;
  for (std::int16_t v : s) sum += static_cast<double>(v) * v;
  return std::sqrt(sum / static_cast<double>(s.size()));
}

using test::haveEgl;

// The words of every cue the coach gave, from summary.json's "cues" ([{"t_s", "text", "limb"}]).
std::vector<std::string> cuesGiven(const std::string& summary) {
  std::vector<std::string> words;
  const std::size_t from = summary.find("\"cues\":[");
  if (from == std::string::npos) return words;
  const std::size_t to = summary.find(']', from);
  const std::string_view key = "\"text\":\"";
  for (std::size_t at = summary.find(key, from); at != std::string::npos && at < to;
       at = summary.find(key, at)) {
    at += key.size();
    const std::size_t end = summary.find('"', at);
    words.push_back(summary.substr(at, end - at));
  }
  return words;
}

// Every cue the coach gave (the words on the screen) was spoken, each at least once.
void expectEveryCueSpoken(const demo::DemoOutcome& r) {
  const auto given = cuesGiven(r.summaryJson);
  for (const std::string& words : given) {
    const bool spoken = std::ranges::any_of(r.spokenCues, [&](const CueRecord& c) {
      return c.fate == CueFate::Spoken && c.cue.words() == words;
    });
    EXPECT_TRUE(spoken) << "\"" << words << "\" was shown and not spoken";
  }
}

demo::DemoOptions quick(bool mistake, const std::string& wav) {
  demo::DemoOptions o = test::quickDemo(mistake);
  o.audioOut = wav;
  return o;
}

TEST(SpeechDemo, TheMistakesTrackHasSpeechForEveryCueAndSilenceBetween) {
  if (!haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  const std::string path = (test::scratchDir("speech-demo") / "mistake.wav").string();
  auto r = demo::runDemoSession(quick(true, path), nullptr);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_TRUE(r->completed);
  auto w = readWav(path);
  ASSERT_TRUE(w) << w.error().message;
  // The track is the session's timeline, to its end or to the end of a cue said as it ended.
  std::int64_t endUs = r->sessionEndUs;
  for (const CueRecord& c : r->spokenCues) endUs = std::max(endUs, c.endUs);
  const double trackS = static_cast<double>(endUs - r->sessionStartUs) * 1e-6;
  EXPECT_NEAR(static_cast<double>(w->samples.size()) / w->sampleRate, trackS, 0.01)
      << "the track is the session's timeline";
  ASSERT_GE(r->spokenCues.size(), 1u) << "the mistake was not cued";
  ASSERT_GE(cuesGiven(r->summaryJson).size(), 1u) << r->summaryJson;
  expectEveryCueSpoken(*r);
  std::vector<bool> speech(w->samples.size(), false);
  for (const CueRecord& c : r->spokenCues) {
    ASSERT_EQ(c.fate, CueFate::Spoken) << c.cue.words() << ": " << cueFateName(c.fate);
    EXPECT_EQ(c.startUs, c.cue.atUs) << "the box had nothing else to say then";
    const auto at = [&](std::int64_t us) {
      return std::min(w->samples.size(),
                      static_cast<std::size_t>(std::llround(
                          static_cast<double>(us - r->sessionStartUs) * 1e-6 * w->sampleRate)));
    };
    const std::size_t from = at(c.startUs), to = at(c.endUs);
    ASSERT_LT(from, to);
    // About a second and a half of speech: its words, loud enough to hear.
    EXPECT_GT(static_cast<double>(to - from) / w->sampleRate, 0.8) << c.cue.words();
    EXPECT_GT(rms(std::span(w->samples).subspan(from, to - from)), 1000.0) << c.cue.words();
    for (std::size_t i = from; i < to; ++i) speech[i] = true;
  }
  std::size_t between = 0;
  for (std::size_t i = 0; i < speech.size(); ++i)
    between += !speech[i] && w->samples[i] != 0 ? 1 : 0;
  EXPECT_EQ(between, 0u) << "samples of sound between the cues";
}

TEST(SpeechDemo, ACorrectPerformerHearsOnlyPraise) {
  if (!haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  const std::string path = (test::scratchDir("speech-demo") / "correct.wav").string();
  auto r = demo::runDemoSession(quick(false, path), nullptr);
  ASSERT_TRUE(r) << r.error().message;
  auto w = readWav(path);
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_GT(w->samples.size(), static_cast<std::size_t>(5 * w->sampleRate));
  expectEveryCueSpoken(*r);
  // No correction: whatever is said is praise, and outside what is said the track is silent.
  std::vector<bool> said(w->samples.size(), false);
  for (const CueRecord& c : r->spokenCues) {
    EXPECT_EQ(c.cue.priority, CuePriority::Praise) << c.cue.words();
    const auto at = [&](std::int64_t us) {
      return std::min(w->samples.size(),
                      static_cast<std::size_t>(std::llround(
                          static_cast<double>(us - r->sessionStartUs) * 1e-6 * w->sampleRate)));
    };
    if (c.fate == CueFate::Spoken)
      for (std::size_t i = at(c.startUs); i < at(c.endUs); ++i) said[i] = true;
  }
  std::size_t other = 0;
  for (std::size_t i = 0; i < said.size(); ++i) other += !said[i] && w->samples[i] != 0 ? 1 : 0;
  EXPECT_EQ(other, 0u) << "sound where no praise was said";
}

TEST(SpeechDemo, TheCommandWritesTheTrackAndListsTheCues) {
  if (!haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  const std::string dir = test::scratchDir("speech-demo-command");
  const auto r = test::runTandem("demo --fast --offscreen --mistake --size 320x180 --every 10000 --out " +
                                 dir + " --audio-out " + dir + "/track.wav");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"speech\":{\"audio_out\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"fate\":\"spoken\""), std::string::npos) << r.out;
  auto w = readWav(dir + "/track.wav");
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_GT(rms(w->samples), 0.0);
}

}  // namespace
}  // namespace tandem::speech
