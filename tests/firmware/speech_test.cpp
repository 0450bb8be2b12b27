// Spoken cues off the loop: espeak-ng's synthesis (length and energy of a cue), the WAV file,
// which cue is said next (priority, the newest, staleness), the speaker on a track (each cue where
// the box would say it, silence between), ALSA's null device, and no sound device: one journal
// line, no speaker.

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <cmath>
#include <thread>

#include "core/base/clock.hpp"  // ManualClock: the test sets it, the speaker waits for it
#include "loop/clock.hpp"
#include "run_command.hpp"
#include "speech_engine.hpp"
#include "speech/alsa_output.hpp"
#include "speech/speaker.hpp"
#include "speech/speech_setup.hpp"
#include "speech/speech_track.hpp"
#include "speech/wav_file.hpp"

namespace tandem::speech {
namespace {

constexpr std::int64_t kS = 1'000'000;

double rms(std::span<const std::int16_t> s) {
  if (s.empty()) return 0;
  double sum = 0;
  for (std::int16_t v : s) sum += static_cast<double>(v) * v;
  return std::sqrt(sum / static_cast<double>(s.size()));
}

const SpeechEngine& engine() { return test::speechEngine(); }

std::string tempPath(const std::string& name) {
  return (test::scratchDir("speech") / name).string();
}

TEST(SpeechEngine, ACueIsAboutASecondAndAHalfOfSpeech) {
  std::vector<std::int16_t> pcm;
  ASSERT_TRUE(engine().synthesize("Watch your left forearm", pcm));
  const double seconds = static_cast<double>(pcm.size()) / engine().sampleRate();
  EXPECT_EQ(engine().sampleRate(), 22050);
  // Four words at 150 a minute with espeak-ng's pauses around them.
  EXPECT_GT(seconds, 0.8);
  EXPECT_LT(seconds, 2.5);
  EXPECT_GT(rms(pcm), 1000.0) << "speech, not silence";
  std::vector<std::int16_t> longer;
  ASSERT_TRUE(engine().synthesize("Keep your upper arms at your sides and lift slowly", longer));
  EXPECT_GT(longer.size(), pcm.size() * 3 / 2);
}

TEST(WavFile, WhatIsWrittenIsReadBack) {
  const std::string path = tempPath("round.wav");
  auto w = WavWriter::create(path, 22050);
  ASSERT_TRUE(w) << w.error().message;
  const std::vector<std::int16_t> a{1, -2, 32767, -32768, 0};
  ASSERT_TRUE(w->write(a));
  ASSERT_TRUE(w->writeSilence(10'000));
  ASSERT_TRUE(w->close());
  auto r = readWav(path);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->sampleRate, 22050);
  ASSERT_EQ(r->samples.size(), 10'005u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(r->samples[i], a[i]);
  EXPECT_EQ(rms(std::span(r->samples).subspan(5)), 0.0);
}

SpokenCue cue(std::string_view words, CuePriority p, std::int64_t atUs, std::uint32_t id) {
  SpokenCue c = SpokenCue::make(words, p, atUs);
  c.id = id;
  return c;
}

TEST(CueScheduler, TheHighestPriorityAndTheNewestOfItIsSaid) {
  CueScheduler s;
  ASSERT_TRUE(s.add(cue("Watch your left hand", CuePriority::Correction, 1 * kS, 0)));
  ASSERT_TRUE(s.add(cue("Well done", CuePriority::Praise, 1 * kS, 1)));
  ASSERT_TRUE(s.add(cue("Watch your right hand", CuePriority::Correction, kS + kS / 2, 2)));
  ASSERT_TRUE(s.add(cue("Watch your neck", CuePriority::Correction, 3 * kS, 3)));  // not shown yet
  SpokenCue out;
  ASSERT_TRUE(s.pick(2 * kS, out));
  EXPECT_EQ(out.words(), "Watch your right hand");
  ASSERT_EQ(s.dropped().size(), 1u);
  EXPECT_EQ(s.dropped()[0].cue.words(), "Watch your left hand");
  EXPECT_EQ(s.dropped()[0].fate, CueFate::Superseded);
  // The praise waits its turn; the correction shown later is not said before it is shown.
  ASSERT_TRUE(s.pick(2 * kS + kS / 2, out));
  EXPECT_EQ(out.words(), "Well done");
  ASSERT_TRUE(s.pick(3 * kS, out));
  EXPECT_EQ(out.words(), "Watch your neck");
  EXPECT_TRUE(s.empty());
}

TEST(CueScheduler, ACueThatWaitedTooLongIsDropped) {
  CueScheduler s;
  ASSERT_TRUE(s.add(cue("Watch your left hand", CuePriority::Correction, 0, 0)));
  ASSERT_TRUE(s.add(cue("Well done", CuePriority::Praise, 0, 1)));
  SpokenCue out;
  // A correction 2.5 s late names a phase of the movement that is over; praise still holds.
  ASSERT_TRUE(s.pick(maxWaitUs(CuePriority::Correction) + kS / 2, out));
  EXPECT_EQ(out.words(), "Well done");
  ASSERT_EQ(s.dropped().size(), 1u);
  EXPECT_EQ(s.dropped()[0].fate, CueFate::Stale);
  ASSERT_TRUE(s.add(cue("Well done", CuePriority::Praise, 0, 2)));
  EXPECT_FALSE(s.pick(maxWaitUs(CuePriority::Praise) + 1, out));
  EXPECT_TRUE(s.empty());
}

TEST(SpokenCue, LongWordsAreCutAtASpace) {
  const std::string words(200, 'a');
  EXPECT_EQ(SpokenCue::make(words, CuePriority::Notice, 0).words().size(), kMaxCueChars);
  const SpokenCue c = SpokenCue::make(std::string(kMaxCueChars - 3, 'b') + " cdefgh",
                                      CuePriority::Notice, 0);
  EXPECT_EQ(c.words(), std::string(kMaxCueChars - 3, 'b'));
}

struct Interval {
  std::size_t from, to;  // samples
};

// Speech (energy) in every spoken cue's interval and nothing at all outside them.
void expectSpeechOnlyAt(const WavData& w, const std::vector<CueRecord>& history,
                        std::int64_t originUs) {
  std::vector<Interval> spoken;
  for (const CueRecord& c : history) {
    if (c.fate != CueFate::Spoken) continue;
    const auto at = [&](std::int64_t us) {
      return static_cast<std::size_t>(std::llround(static_cast<double>(us - originUs) * 1e-6 *
                                                   w.sampleRate));
    };
    spoken.push_back({at(c.startUs), std::min(at(c.endUs), w.samples.size())});
    ASSERT_LT(spoken.back().from, spoken.back().to) << c.cue.words().data();
    EXPECT_GT(rms(std::span(w.samples).subspan(spoken.back().from,
                                               spoken.back().to - spoken.back().from)),
              500.0)
        << "no speech where \"" << c.cue.words() << "\" was said";
  }
  std::size_t outside = 0, loud = 0;
  for (std::size_t i = 0; i < w.samples.size(); ++i) {
    bool in = false;
    for (const Interval& s : spoken) in = in || (i >= s.from && i < s.to);
    if (in) continue;
    ++outside;
    loud += w.samples[i] != 0 ? 1 : 0;
  }
  EXPECT_GT(outside, 0u);
  EXPECT_EQ(loud, 0u) << "sound between the cues";
}

TEST(Speaker, OnATrackEachCueSoundsWhereTheBoxWouldSayItAndSilenceBetween) {
  const std::string path = tempPath("track.wav");
  auto wav = WavWriter::create(path, engine().sampleRate());
  ASSERT_TRUE(wav);
  SpeechTrack track(std::move(*wav));
  ManualClock clock;
  const std::int64_t origin = 100 * kS;  // the session's start on the loop's clock
  track.setOrigin(origin);
  clock.set(origin);
  auto speaker = Speaker::start(engine(), track, clock, 100, nullptr);
  // One at a time: B comes while A sounds and C supersedes it; D alone; F is long and G, shown
  // while it sounds, has waited too long by its end.
  speaker->say("Watch your left hand", CuePriority::Correction, origin + 1 * kS);          // A
  speaker->say("Watch your right hand", CuePriority::Correction, origin + 1 * kS + 300'000);  // B
  speaker->say("Watch your left forearm", CuePriority::Correction, origin + 1 * kS + 500'000);  // C
  speaker->say("Watch your neck", CuePriority::Correction, origin + 7 * kS);  // D
  speaker->say("Keep your upper arms at your sides, lift the bar slowly and breathe out",
               CuePriority::Correction, origin + 11 * kS);  // F
  speaker->say("Watch your right thigh", CuePriority::Correction, origin + 11 * kS + 100'000);  // G
  // Nothing is said before the loop's clock reaches it.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(speaker->counters().spoken, 0u);
  clock.set(origin + 1 * kS);
  for (int i = 0; i < 2000 && speaker->counters().spoken == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(speaker->counters().spoken, 1u);
  clock.set(origin + 30 * kS);
  speaker->finish();
  ASSERT_TRUE(track.finish(origin + 20 * kS));

  const auto h = speaker->history();
  ASSERT_EQ(h.size(), 6u);
  auto fate = [&](std::string_view words) {
    for (const CueRecord& c : h)
      if (c.cue.words() == words) return c;
    return CueRecord{};
  };
  EXPECT_EQ(fate("Watch your left hand").fate, CueFate::Spoken);
  EXPECT_EQ(fate("Watch your left hand").startUs, origin + 1 * kS);
  EXPECT_EQ(fate("Watch your right hand").fate, CueFate::Superseded);
  EXPECT_EQ(fate("Watch your left forearm").fate, CueFate::Spoken);
  EXPECT_EQ(fate("Watch your left forearm").startUs, fate("Watch your left hand").endUs);
  EXPECT_EQ(fate("Watch your neck").fate, CueFate::Spoken);
  EXPECT_EQ(fate("Watch your neck").startUs, origin + 7 * kS);
  EXPECT_EQ(fate("Watch your right thigh").fate, CueFate::Stale);

  auto w = readWav(path);
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_NEAR(static_cast<double>(w->samples.size()) / w->sampleRate, 20.0, 0.001);
  expectSpeechOnlyAt(*w, std::vector<CueRecord>(h.begin(), h.end()), origin);
}

TEST(Speaker, TheVolumeScalesTheVoiceAndAMuteSilencesWhatWaits) {
  const std::string path = tempPath("quiet.wav");
  auto wav = WavWriter::create(path, engine().sampleRate());
  ASSERT_TRUE(wav);
  SpeechTrack track(std::move(*wav));
  ManualClock clock;
  auto speaker = Speaker::start(engine(), track, clock, 25, nullptr);
  speaker->say("Watch your left hand", CuePriority::Correction, 0);
  for (int i = 0; i < 2000 && speaker->counters().spoken == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  speaker->say("Watch your neck", CuePriority::Correction, 5 * kS);  // the clock is not there yet
  speaker->hush();
  for (int i = 0; i < 2000 && speaker->counters().hushed == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  clock.set(10 * kS);
  speaker->finish();
  ASSERT_TRUE(track.finish(10 * kS));
  EXPECT_EQ(speaker->counters().spoken, 1u);
  EXPECT_EQ(speaker->counters().hushed, 1u);

  std::vector<std::int16_t> full;
  ASSERT_TRUE(engine().synthesize("Watch your left hand", full));
  auto w = readWav(path);
  ASSERT_TRUE(w);
  const auto h = speaker->history();
  ASSERT_EQ(h.size(), 2u);
  ASSERT_EQ(h[0].fate, CueFate::Spoken);
  const auto end = static_cast<std::size_t>(
      std::llround(static_cast<double>(h[0].endUs) * 1e-6 * w->sampleRate));
  ASSERT_LE(end, w->samples.size());
  EXPECT_NEAR(rms(std::span(w->samples).subspan(0, end)) / rms(full), 0.25, 0.02);
  EXPECT_EQ(rms(std::span(w->samples).subspan(end)), 0.0) << "the muted cue sounded";
}

TEST(AlsaOutput, TheNullDeviceTakesACue) {
  auto out = AlsaOutput::open("null", engine().sampleRate());
  ASSERT_TRUE(out) << out.error().message;
  std::vector<std::int16_t> pcm;
  ASSERT_TRUE(engine().synthesize("Watch your left hand", pcm));
  std::atomic<bool> cut{false};
  EXPECT_TRUE((*out)->play(pcm, 0, cut));
  EXPECT_TRUE((*out)->play(pcm, 0, cut)) << "a second utterance after the first one's drain";
}

TEST(AlsaOutput, NoSuchDeviceIsAnErrorThatSaysSo) {
  auto out = AlsaOutput::open("tandem-no-such-device", 22050);
  ASSERT_FALSE(out);
  EXPECT_EQ(out.error().code, ErrorCode::NotFound);
  EXPECT_NE(out.error().message.find("no sound device 'tandem-no-such-device'"), std::string::npos)
      << out.error().message;
}

TEST(Voice, NoSoundDeviceGivesOneJournalLineAndNoSpeaker) {
  service::LogQueue queue(16);
  loop::SimulatedClock clock;
  testing::internal::CaptureStderr();
  std::unique_ptr<Speaker> none;
  {
    service::LogDrain log(queue, service::LogSink::Stderr);
    config::SpeechConfig cfg;
    cfg.device = "tandem-no-such-device";
    Voice v = openVoice(cfg, clock, log);
    EXPECT_EQ(v.speaker, nullptr);
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("no sound device 'tandem-no-such-device'"), std::string::npos) << err;
  EXPECT_NE(err.find("cues are shown, not spoken"), std::string::npos) << err;
}

TEST(Voice, TheNullDeviceSpeaks) {
  service::LogQueue queue(16);
  loop::SimulatedClock clock;
  service::LogDrain log(queue, service::LogSink::Stderr);
  config::SpeechConfig cfg;
  cfg.device = "null";
  Voice v = openVoice(cfg, clock, log);
  ASSERT_NE(v.speaker, nullptr);
  v.speaker->say("Watch your left hand", CuePriority::Correction, clock.nowUs());
  for (int i = 0; i < 5000 && v.speaker->counters().spoken == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(v.speaker->counters().spoken, 1u);
}

// The kiosk itself on a box without the configured sound device: it says so once and runs on.
TEST(Voice, TheKioskGoesOnWithoutASoundDevice) {
  const std::string dir = test::scratchDir("speech-kiosk");
  test::writeFile(dir + "/tandem.toml", R"([[sensors]]
kind = "virtual"
placement = "front"
[screen]
kind = "offscreen"
width = 320
height = 240
[inputs.gpio]
enabled = false
[speech]
device = "tandem-no-such-device"
[paths]
routines_dir = ")" TANDEM_SOURCE_DIR R"(/firmware/routines"
)");
  // Its journal (standard error here) to a file of its own: the shell runs it in the background.
  // It runs a few seconds once running; under emulation (the binary started through qemu-user)
  // its first frames, the virtual Kinect's and llvmpipe's, take many times longer.
  const std::string runFor = test::tandemIsEmulated() ? "20" : "3";
  const auto r = test::runTandem("kiosk --config " + dir + "/tandem.toml --state " + dir +
                                 "/state 2>" + dir + "/journal & pid=$!; for i in $(seq 600); do "
                                 "grep -q 'kiosk running' " + dir + "/journal && break; sleep 0.1; "
                                 "done; sleep " + runFor + "; kill -TERM $pid; wait $pid");
  std::ifstream in(dir + "/journal");
  const std::string journal((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(r.exitCode, 0) << r.err << journal;
  std::size_t lines = 0;
  for (std::size_t at = 0; (at = journal.find("no sound device", at)) != std::string::npos; ++at)
    ++lines;
  EXPECT_EQ(lines, 1u) << journal;
  EXPECT_NE(journal.find("kiosk running"), std::string::npos) << journal;
  EXPECT_NE(journal.find("kiosk stopped after"), std::string::npos) << journal;
  EXPECT_EQ(journal.find("kiosk stopped after 0 frames"), std::string::npos) << journal;
}

}  // namespace
}  // namespace tandem::speech
