// The live repetition count on real recordings (tests tier `data`; core/repetitions.hpp): UI-PRMD
// takes of one repetition each, played one after another, as a session's "3 of 10". The count
// shown never goes down, never reads above the count the session ends with, and catches up with
// the repetitions done as they are done, rather than at the session's end. The recordings live
// outside the project (TANDEM_SHARED_DATA); without them these tests skip, saying so.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "core/repetitions.hpp"
#include "core/routine.hpp"
#include "io/recording_input.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;

fs::path uiPrmd() {
  const char* d = std::getenv("TANDEM_SHARED_DATA");
  return d ? fs::path(d) / "ui-prmd" : fs::path();
}

fs::path take(const char* movement, int subject, int e) {
  char name[64];
  std::snprintf(name, sizeof name, "%s/correct/%s_s%02d_e%02d.txt", movement, movement, subject, e);
  return uiPrmd() / name;
}

std::vector<Skeleton> load(const fs::path& p) {
  auto r = io::loadRecording(p.string(), SkeletonFormat::KinectV1Text);
  EXPECT_TRUE(r) << p << ": " << r.error().message;
  return r ? *r : std::vector<Skeleton>{};
}

TEST(LiveRepetitionCount, ShownAsTheRepetitionsAreDoneNeverAboveTheFinalCount) {
  if (uiPrmd().empty() || !fs::is_directory(uiPrmd()))
    GTEST_SKIP() << "real recordings not found at '" << uiPrmd().string()
                 << "' (set TANDEM_SHARED_DATA to the shared data folder)";
  // Shoulder extension and rotation: the movements where the expert's count misses most (the
  // person's arms move otherwise than the expert's, the takes do not end at rest), so that the
  // count at the end is the person's own; before the live tally it read 0 throughout for three
  // of these sequences, and the session ended saying 6.
  constexpr int kTakes = 6;
  for (const char* movement : {"m08", "m09"}) {
    for (int subject = 1; subject <= 5; ++subject) {
      SCOPED_TRACE(std::string(movement) + " subject " + std::to_string(subject));
      auto expert = expertRepetitions(load(take(movement, subject == 1 ? 2 : 1, 5)));
      ASSERT_TRUE(expert) << expert.error().message;
      std::vector<Skeleton> played;
      std::vector<std::size_t> takeEnds;
      for (int e = 1; e <= kTakes; ++e) {
        const auto frames = load(take(movement, subject, e));
        played.insert(played.end(), frames.begin(), frames.end());
        takeEnds.push_back(played.size());
      }
      for (std::size_t t = 0; t < played.size(); ++t)
        played[t].timestampUs = std::int64_t(t) * kRoutineFramePeriodUs;
      auto counted = countRepetitions(*expert, played);
      ASSERT_TRUE(counted);
      ASSERT_EQ(counted->live.size(), played.size());
      for (std::size_t t = 0; t < played.size(); ++t) {
        ASSERT_LE(counted->live[t], counted->count) << "frame " << t;
        if (t > 0) {
          ASSERT_GE(counted->live[t], counted->live[t - 1]) << "frame " << t;
        }
      }
      // Where the session's count is right, the count shown is at most one behind the takes
      // done from the third on (the person's own period is found in two of them; the last
      // repetition is sure once it is whole).
      if (counted->count != std::size_t(kTakes)) continue;
      for (std::size_t k = 3; k <= takeEnds.size(); ++k) {
        EXPECT_GE(counted->live[takeEnds[k - 1] - 1] + 1, k) << "after take " << k;
      }
    }
  }
}

}  // namespace
}  // namespace tandem
