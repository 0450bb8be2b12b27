// `tandem record --source virtual`: an expert's routine recorded without a Kinect (the virtual
// Kinect's canonical person), trimmed, with steps at the marks, as a person runs the command.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/routine_file.hpp"
#include "io/sha256.hpp"
#include "run_command.hpp"

namespace tandem {
namespace {

TEST(RecordCommand, RecordsTheVirtualExpertTrimmedWithItsSteps) {
  const std::string d = test::scratchDir("record-virtual");
  auto r = test::runTandem("record --out " + d +
                           "/take.routine --name 'Bar curl take' "
                           "--source virtual --exercise bar-curl --seconds 4 --start 0.5 "
                           "--stop 3.5 --mark 1.5 --caption Lift --caption Lower");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("bar-curl-take"), std::string::npos) << r.out;
  const std::string bytes = test::readFile(d + "/take.routine");
  auto routine = decodeRoutine(std::as_bytes(std::span(bytes.data(), bytes.size())), io::sha256Hex);
  ASSERT_TRUE(routine) << routine.error().message;
  EXPECT_EQ(routine->id, "bar-curl-take");
  EXPECT_NEAR(static_cast<double>(routine->frames.size()), 3.0 * 30, 2);
  ASSERT_EQ(routine->steps.size(), 2u);
  EXPECT_EQ(routine->steps[0].caption, "Lift");
  EXPECT_EQ(routine->steps[1].caption, "Lower");
  EXPECT_NEAR(static_cast<double>(routine->steps[1].firstFrame), 1.0 * 30, 2);
}

Result<Routine> readRoutine(const std::string& path) {
  const std::string bytes = test::readFile(path);
  return decodeRoutine(std::as_bytes(std::span(bytes.data(), bytes.size())), io::sha256Hex);
}

TEST(RecordCommand, AddsATakeToAnExistingRoutine) {
  const std::string d = test::scratchDir("record-add-take");
  auto first = test::runTandem("record --out " + d +
                               "/r.routine --name 'Bar curl' --version 4 --source virtual "
                               "--exercise bar-curl --seconds 4 --mark 1.5 --caption Lift");
  ASSERT_EQ(first.exitCode, 0) << first.err;
  auto added = test::runTandem("record --out " + d + "/r.routine --add-to " + d +
                               "/r.routine --source virtual --exercise bar-curl --seconds 3");
  ASSERT_EQ(added.exitCode, 0) << added.err;
  EXPECT_NE(added.out.find("2 takes"), std::string::npos) << added.out;
  auto r = readRoutine(d + "/r.routine");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->formatVersion, 2u);
  EXPECT_EQ(r->id, "bar-curl");
  EXPECT_EQ(r->version, 5u);  // its content changed
  ASSERT_EQ(r->takes(), 2u);
  EXPECT_NEAR(static_cast<double>(r->frames.size()), 4.0 * 30, 2);  // the first take unchanged
  EXPECT_NEAR(static_cast<double>(r->moreTakes[0].size()), 3.0 * 30, 2);
  ASSERT_EQ(r->steps.size(), 2u);  // of the first take, from its mark
  EXPECT_EQ(r->steps[0].caption, "Lift");

  auto broken = test::runTandem("record --out " + d + "/x.routine --add-to " + d +
                                "/none.routine --source virtual --exercise bar-curl");
  EXPECT_EQ(broken.exitCode, 2);
  auto nameless = test::runTandem("record --out " + d +
                                  "/x.routine --source virtual "
                                  "--exercise bar-curl");
  EXPECT_EQ(nameless.exitCode, 2);
  EXPECT_NE(nameless.err.find("--name is required"), std::string::npos) << nameless.err;
}

TEST(RecordCommand, WritesTheAuthorsCuesIntoTheRoutine) {
  const std::string d = test::scratchDir("record-cues");
  auto r = test::runTandem("record --out " + d +
                           "/c.routine --name Curl --source virtual --exercise bar-curl "
                           "--seconds 3 --cue 'left-upper-arm forward Tuck your elbow in' "
                           "--cue 'right-thigh low Knee up to the hip'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  auto routine = readRoutine(d + "/c.routine");
  ASSERT_TRUE(routine) << routine.error().message;
  EXPECT_EQ(routine->formatVersion, 2u);
  ASSERT_EQ(routine->cues.size(), 2u);
  EXPECT_EQ(limbName(routine->cues[0].limb), "left upper arm");
  EXPECT_EQ(routine->cues[0].kind, coaching::CueKind::Forward);
  EXPECT_EQ(routine->cues[0].text, "Tuck your elbow in");
  EXPECT_EQ(limbName(routine->cues[1].limb), "right thigh");
  EXPECT_EQ(routine->cues[1].kind, coaching::CueKind::Low);

  // Added with a take: the same limb and kind get the new words, the others stay.
  auto more = test::runTandem("record --out " + d + "/c.routine --add-to " + d +
                              "/c.routine --source virtual --exercise bar-curl --seconds 3 "
                              "--cue 'left-upper-arm forward Elbows to your ribs'");
  ASSERT_EQ(more.exitCode, 0) << more.err;
  auto again = readRoutine(d + "/c.routine");
  ASSERT_TRUE(again) << again.error().message;
  ASSERT_EQ(again->cues.size(), 2u);
  EXPECT_EQ(again->cues[0].text, "Elbows to your ribs");
  EXPECT_EQ(again->cues[1].text, "Knee up to the hip");

  for (const char* bad : {"'left-upper-arm sideways Tuck in'", "'left-elbow forward Tuck in'",
                          "'left-upper-arm forward'"}) {
    auto refused = test::runTandem("record --out " + d +
                                   "/x.routine --name X --source virtual --exercise bar-curl "
                                   "--cue " + bad);
    EXPECT_EQ(refused.exitCode, 2) << bad;
    EXPECT_NE(refused.err.find("LIMB KIND words"), std::string::npos) << refused.err;
  }
}

TEST(RecordCommand, TheVirtualSourceNeedsAKnownExerciseAndNoRecording) {
  const std::string d = test::scratchDir("record-virtual-bad");
  auto unknown = test::runTandem("record --out " + d +
                                 "/t.routine --name T --source virtual "
                                 "--exercise cartwheel");
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_NE(unknown.err.find("unknown exercise 'cartwheel'"), std::string::npos) << unknown.err;
  auto missing = test::runTandem("record --out " + d + "/t.routine --name T --source virtual");
  EXPECT_EQ(missing.exitCode, 2);
  // Said as what is missing (not as a RECORDING file that was never given).
  EXPECT_NE(missing.err.find("--source virtual needs --exercise E"), std::string::npos)
      << missing.err;
  auto other = test::runTandem("record --out " + d + "/t.routine --name T --source kinect");
  EXPECT_EQ(other.exitCode, 2);
  EXPECT_NE(other.err.find("--source is replay RECORDING or virtual --exercise E"),
            std::string::npos)
      << other.err;
}

}  // namespace
}  // namespace tandem
