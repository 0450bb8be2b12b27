#include "cli/reps_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include "cli/json.hpp"

namespace tandem::cli {
namespace {

constexpr double kRealShare = 0.95;
// The subjects whose sequences the constants were chosen on (repetitions.hpp).
constexpr bool chosenOn(int subject) { return subject <= 2; }

}  // namespace

bool printVirtualReps(const std::vector<eval::VirtualRepGroup>& groups, float toleranceDeg,
                      bool json) {
  bool pass = true;
  JsonWriter j;
  j.beginObject().key("exercises").beginArray();
  for (const auto& g : groups) {
    std::size_t exact = 0;
    MotionAngles worst{}, bias{};
    std::size_t biased = 0;
    for (const auto& c : g.checks) {
      exact += c.counted == c.truth;
      if (std::isnan(c.meanError[0])) continue;  // not every repetition ranged: not compared
      ++biased;
      for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
        bias[a] += c.meanError[a];
        if (g.worked[a]) worst[a] = std::max(worst[a], c.worstError[a]);
      }
    }
    // A performance whose repetitions are not all ranged cannot show its ranges within.
    bool within = biased == g.checks.size();
    for (std::size_t a = 0; a < kMotionAngleCount; ++a)
      if (g.worked[a]) within = within && worst[a] <= toleranceDeg;
    pass = pass && exact == g.checks.size() && within;
    if (!json) {
      std::printf("\n== %s == expert: %zu repetitions of %zu part(s); counted exactly %zu of %zu\n",
                  g.exercise.c_str(), g.expertRepetitions, g.phases, exact, g.checks.size());
      if (g.uncalibrated)
        std::printf("  calibration refused in %zu performance(s): the true placement used\n",
                    g.uncalibrated);
      // The expert's excursions alone, and how many of the counted repetitions have a range
      // (where the count is the person's own, their own whole repetitions: repetitions.hpp).
      for (const auto& c : g.checks)
        std::printf("  %-9s %-32s truth %zu counted %zu (expert's %zu, ranged %zu)%s\n",
                    c.mistaken ? "mistaken" : "correct", c.who.c_str(), c.truth, c.counted,
                    c.expertCount, c.ranged, c.truth == c.counted ? "" : "  WRONG");
      if (biased < g.checks.size())
        std::printf(
            "  ranges compared on %zu of %zu performances (the others: a count that is not "
            "the truth's, or repetitions without a range)\n",
            biased, g.checks.size());
      for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
        if (!g.worked[a]) continue;
        std::printf("  %-26.*s target %6.1f deg, largest error per repetition %5.1f deg, mean "
                    "%+5.1f%s\n",
                    int(motionAngleName(a).size()), motionAngleName(a).data(), double(g.target[a]),
                    double(worst[a]), biased ? double(bias[a]) / double(biased) : 0.0,
                    worst[a] <= toleranceDeg ? "" : "  OVER");
      }
    }
    j.beginObject().key("exercise").value(g.exercise);
    j.key("expert_repetitions").value(g.expertRepetitions).key("phases").value(g.phases);
    j.key("counted_exactly").value(exact).key("performances").value(g.checks.size());
    j.key("uncalibrated").value(g.uncalibrated).key("ranges_compared").value(biased);
    j.key("rom").beginObject();
    for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
      if (!g.worked[a]) continue;
      j.key(motionAngleName(a)).beginObject().key("target").value(double(g.target[a]), 1);
      j.key("largest_error").value(double(worst[a]), 2).endObject();
    }
    j.endObject().key("checks").beginArray();
    for (const auto& c : g.checks) {
      j.beginObject().key("who").value(c.who).key("mistaken").value(c.mistaken ? 1 : 0);
      j.key("truth").value(c.truth).key("counted").value(c.counted);
      j.key("expert_count").value(c.expertCount).key("ranged").value(c.ranged);
      if (!std::isnan(c.meanError[0])) {  // compared: each worked angle's largest error
        j.key("largest_error").beginObject();
        for (std::size_t a = 0; a < kMotionAngleCount; ++a)
          if (g.worked[a]) j.key(motionAngleName(a)).value(double(c.worstError[a]), 2);
        j.endObject();
      }
      j.endObject();
    }
    j.endArray().endObject();
  }
  j.endArray().key("pass").value(pass ? "yes" : "no").endObject();
  if (json) std::printf("%s\n", j.str().c_str());
  return pass;
}

bool printRepeatedRecordings(const std::vector<eval::SequenceCount>& seqs, bool json,
                             bool wrong) {
  struct Tally {
    std::size_t right = 0, all = 0;
    double share() const { return all ? double(right) / double(all) : 0.0; }
  };
  std::map<std::string, std::array<Tally, 2>> byMovement;  // [0] chosen on, [1] left out
  std::array<Tally, 2> total;
  std::array<std::array<Tally, 2>, 7> byK{};
  for (const auto& s : seqs) {
    const std::size_t part = chosenOn(s.subject) ? 0 : 1;
    const bool right = s.counted == s.truth;
    for (Tally* t : {&byMovement[s.movement][part], &total[part], &byK[std::min<std::size_t>(s.truth, 6)][part]}) {
      t->all++;
      t->right += right;
    }
  }
  const bool pass = total[1].all > 0 && total[1].share() >= kRealShare;
  if (json) {
    JsonWriter j;
    j.beginObject().key("chosen_on").beginObject().key("sequences").value(total[0].all);
    j.key("counted_right").value(total[0].share(), 4).endObject();
    j.key("left_out").beginObject().key("sequences").value(total[1].all);
    j.key("counted_right").value(total[1].share(), 4).endObject();
    j.key("movements").beginObject();
    for (const auto& [m, t] : byMovement) {
      j.key(m).beginObject().key("chosen_on").value(t[0].share(), 4);
      j.key("left_out").value(t[1].share(), 4).endObject();
    }
    j.endObject().key("pass").value(pass ? "yes" : "no").endObject();
    std::printf("%s\n", j.str().c_str());
    return pass;
  }
  std::printf("%-10s %22s %22s\n", "movement", "subjects 1-2 (chosen)", "others (left out)");
  for (const auto& [m, t] : byMovement)
    std::printf("%-10s %8zu/%-4zu %6.1f %% %8zu/%-4zu %6.1f %%\n", m.c_str(), t[0].right, t[0].all,
                100 * t[0].share(), t[1].right, t[1].all, 100 * t[1].share());
  for (std::size_t k = 1; k <= 6; ++k)
    std::printf("k = %zu      %8zu/%-4zu %6.1f %% %8zu/%-4zu %6.1f %%\n", k, byK[k][0].right,
                byK[k][0].all, 100 * byK[k][0].share(), byK[k][1].right, byK[k][1].all,
                100 * byK[k][1].share());
  std::printf("all        %8zu/%-4zu %6.1f %% %8zu/%-4zu %6.1f %%\n", total[0].right, total[0].all,
              100 * total[0].share(), total[1].right, total[1].all, 100 * total[1].share());
  // The live count behind the final one when the last file ended (never ahead of it): by the
  // last repetition, which is sure only as it ends, and by more.
  std::array<std::size_t, 2> behind{}, behindMore{};
  for (const auto& s : seqs) {
    behind[chosenOn(s.subject) ? 0 : 1] += s.liveAtEnd < s.counted;
    behindMore[chosenOn(s.subject) ? 0 : 1] += s.liveAtEnd + 1 < s.counted;
  }
  std::printf("live count behind the final at the end %7zu %23zu\n", behind[0], behind[1]);
  std::printf("  by more than one %27zu %23zu\n", behindMore[0], behindMore[1]);
  // Where the count went wrong: by how much, per movement (a join between files counted as a
  // repetition, a repetition split by a hold, or the expert's one cycle found as two).
  std::map<std::string, std::map<long, std::size_t>> off;
  for (const auto& s : seqs)
    if (s.counted != s.truth) ++off[s.movement][long(s.counted) - long(s.truth)];
  if (!off.empty()) std::printf("\nwrong counts, counted minus true (sequences):\n");
  for (const auto& [m, by] : off) {
    std::printf("%-10s", m.c_str());
    for (const auto& [d, n] : by) std::printf(" %+ld: %zu", d, n);
    std::printf("\n");
  }
  if (wrong && !off.empty())
    std::printf("\nsequence                   true counted  expert halves  own: period matched "
                "spanned furthest\n");
  for (const auto& s : seqs)
    if (wrong && s.counted != s.truth)
      std::printf("%s s%02d %-9s e%02d-e%02zu %4zu %7zu %7zu %6zu %11zu %7zu %7zu %8.2f\n",
                  s.movement.c_str(), s.subject, s.correct ? "correct" : "incorrect", s.firstTake,
                  std::size_t(s.firstTake) + s.truth - 1, s.truth, s.counted, s.expertCount,
                  s.halves, s.own.period, s.own.count, s.own.spanned, double(s.own.furthest));
  return pass;
}

}  // namespace tandem::cli
