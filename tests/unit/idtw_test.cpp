#include "core/idtw.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/grading.hpp"
#include "synthetic_person.hpp"

namespace tandem {
namespace {

using test::armRaise;
using test::marching;
using test::perform;

// Open-end DTW on the full grid in double precision, straight from SPEC §7: D_i after each of
// the user's frames.
std::vector<JointCosts> bruteForce(const std::vector<JointDirections>& user,
                                   const std::vector<JointDirections>& expert) {
  const std::size_t n = user.size(), m = expert.size();
  std::vector<JointCosts> out(n);
  for (std::size_t i = 1; i < kJointCount; ++i) {
    std::vector<std::vector<double>> g(n, std::vector<double>(m));
    for (std::size_t a = 0; a < n; ++a) {
      for (std::size_t b = 0; b < m; ++b) {
        const double c = (user[a][i] - expert[b][i]).cast<double>().norm();
        double best;
        if (a == 0 && b == 0) {
          best = 0;
        } else {
          best = std::numeric_limits<double>::infinity();
          if (a > 0) best = std::min(best, g[a - 1][b]);
          if (a > 0 && b > 0) best = std::min(best, g[a - 1][b - 1]);
          if (b > 0) best = std::min(best, g[a][b - 1]);
        }
        g[a][b] = c + best;
      }
      double mn = std::numeric_limits<double>::infinity();
      for (std::size_t b = 0; b < m; ++b) mn = std::min(mn, g[a][b]);
      out[a][i] = static_cast<float>(mn / double(a + 1));
    }
  }
  return out;
}

std::vector<JointDirections> randomDirections(std::size_t frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, 1);
  std::vector<JointDirections> out(frames);
  for (auto& f : out) {
    f[0] = Vec3::Zero();
    for (std::size_t i = 1; i < kJointCount; ++i) f[i] = Vec3(n(rng), n(rng), n(rng)).normalized();
  }
  return out;
}

// The paper's features: these tests check the paper's per-joint warping (eq. 5) literally.
std::vector<JointDirections> features(const std::vector<Skeleton>& frames) {
  auto f = recordingFeatures(frames, GradingMethod::Paper);
  EXPECT_TRUE(f) << f.error().message;
  return f ? *f : std::vector<JointDirections>{};
}

void expectMatchesBruteForce(const std::vector<JointDirections>& user,
                             const std::vector<JointDirections>& expert, std::size_t window) {
  IdtwBank bank;
  ASSERT_TRUE(bank.configure(expert.size() + 7, window));
  ASSERT_TRUE(bank.setExpert(expert));
  const auto reference = bruteForce(user, expert);
  for (std::size_t a = 0; a < user.size(); ++a) {
    bank.push(user[a]);
    const JointCosts d = bank.costs();
    EXPECT_EQ(d[0], 0.0f);
    for (std::size_t i = 1; i < kJointCount; ++i) {
      ASSERT_NEAR(d[i], reference[a][i], 1e-5f + 1e-5f * reference[a][i])
          << "user frame " << a << ", joint " << jointName(i);
    }
  }
}

TEST(Idtw, IncrementalEqualsBruteForceOnRandomSequences) {
  expectMatchesBruteForce(randomDirections(45, 1), randomDirections(60, 2), 0);
  expectMatchesBruteForce(randomDirections(80, 3), randomDirections(31, 4), 0);  // N > M
  expectMatchesBruteForce(randomDirections(1, 5), randomDirections(1, 6), 0);
}

TEST(Idtw, IncrementalEqualsBruteForceOnRealisticMotion) {
  const auto expert = features(perform(armRaise, 150));
  const auto user = features(perform(armRaise, 120, 1.6f, [](float t) { return t * t; }));
  expectMatchesBruteForce(user, expert, 0);
}

TEST(Idtw, WindowEqualsFullWidthWhileTheBestPathStaysInside) {
  // A shorter, differently paced, differently sized user: the best path keeps near the diagonal
  // of the time warp, well inside a band of 41 frames (each joint's own minimum, paper eq. 5).
  const auto expert = features(perform(marching, 240));
  const auto user = features(
      perform(marching, 200, 1.58f, [](float t) { return t + 0.05f * std::sin(6.2831853f * t); }));
  expectMatchesBruteForce(user, expert, 41);
}

TEST(Idtw, ANarrowWindowThatCannotFollowTheUserCostsMore) {
  // The user rushes through the routine three times faster: a band of 5 frames cannot keep up,
  // so its cost must exceed the full width's (the band really bounds the search).
  const auto expert = features(perform(marching, 300));
  const auto user = features(perform(marching, 100));
  IdtwBank full, narrow;
  ASSERT_TRUE(full.configure(300, 0));
  ASSERT_TRUE(narrow.configure(300, 5));
  ASSERT_TRUE(full.setExpert(expert));
  ASSERT_TRUE(narrow.setExpert(expert));
  for (const auto& u : user) {
    full.push(u);
    narrow.push(u);
  }
  EXPECT_GT(sessionCost(narrow.costs()), 1.5f * sessionCost(full.costs()) + 1e-3f);
  EXPECT_LT(narrow.bandEnd() - narrow.bandBegin() + 1, 6u);
}

TEST(Idtw, ASlowerOrFasterButOtherwiseIdenticalUserCostsNearlyNothing) {
  const auto expert = features(perform(armRaise, 150));
  auto costAgainstExpert = [&](const std::vector<JointDirections>& user) {
    IdtwBank bank;
    EXPECT_TRUE(bank.configure(150, 0));
    EXPECT_TRUE(bank.setExpert(expert));
    for (const auto& u : user) bank.push(u);
    return bank.costs();
  };
  for (std::size_t frames : {90u, 150u, 260u}) {
    const JointCosts d = costAgainstExpert(features(perform(armRaise, frames)));
    for (std::size_t i = 1; i < kJointCount; ++i) {
      // 0.02 is a mean direction error of about one degree.
      EXPECT_LT(d[i], 0.02f) << frames << " frames, " << jointName(i);
    }
  }
  // The same user doing it wrong (arms only half raised) costs an order of magnitude more.
  const JointCosts fast = costAgainstExpert(features(perform(armRaise, 90)));
  const JointCosts wrong = costAgainstExpert(features(perform(
      [](float t) {
        test::PoseAngles a = armRaise(t);
        a.leftArmRaise = a.rightArmRaise = 0.15f + (a.leftArmRaise - 0.15f) * 0.5f;
        return a;
      },
      90)));
  EXPECT_GT(sessionCost(wrong), 10 * sessionCost(fast));
}

TEST(Idtw, TracksWhereTheUserIsInTheRoutine) {
  const auto expert = features(perform(armRaise, 200));
  const auto user = features(perform(armRaise, 200));
  IdtwBank bank;
  ASSERT_TRUE(bank.configure(200, 31));
  ASSERT_TRUE(bank.setExpert(expert));
  for (std::size_t a = 0; a < 100; ++a) bank.push(user[a]);
  EXPECT_NEAR(double(bank.bestExpertFrame()), 99.0, 3.0);
}

TEST(Idtw, RefusesARoutineLongerThanItsCapacity) {
  IdtwBank bank;
  ASSERT_TRUE(bank.configure(10, 0));
  auto r = bank.setExpert(randomDirections(11, 9));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
  EXPECT_FALSE(IdtwBank().configure(0, 0));
}

TEST(Idtw, ResetStartsANewSession) {
  const auto expert = randomDirections(40, 10);
  const auto user = randomDirections(30, 11);
  IdtwBank bank;
  ASSERT_TRUE(bank.configure(40, 0));
  ASSERT_TRUE(bank.setExpert(expert));
  for (const auto& u : user) bank.push(u);
  const JointCosts first = bank.costs();
  bank.reset();
  EXPECT_EQ(bank.userFrames(), 0u);
  for (const auto& u : user) bank.push(u);
  EXPECT_EQ(bank.costs(), first);
}

// Marching by a person of another stature whose pace runs ahead of the expert's and behind it
// (the phase t + wobble sin(2 pi t)), in the product's features.
Result<RoutineFeatures> wobblingMarcher(std::size_t frames, float stature, float wobble) {
  return routineFeatures(perform(marching, frames, stature, [wobble](float t) {
    return t + wobble * std::sin(6.2831853f * t);
  }));
}

// The product's shared path (SPEC §7.1): the band and the full width grade the same performance
// alike, frame by frame and at the closed end, when the one path stays inside the band.
TEST(IdtwShared, WindowEqualsFullWidthOnTheSamePerformance) {
  auto expert = routineFeatures(perform(marching, 240));
  auto user = wobblingMarcher(200, 1.58f, 0.05f);
  ASSERT_TRUE(expert && user);
  IdtwBank full, band;
  ASSERT_TRUE(full.configure(240, 0, WarpPath::Shared));
  ASSERT_TRUE(band.configure(240, 81, WarpPath::Shared));
  ASSERT_TRUE(full.setExpert(expert->features, expert->weights));
  ASSERT_TRUE(band.setExpert(expert->features, expert->weights));
  const JointCosts tau = deadZone(user->noise, expert->noise);
  full.setDeadZone(tau);
  band.setDeadZone(tau);
  for (std::size_t a = 0; a < user->features.size(); ++a) {
    full.push(user->features[a], &user->weights[a]);
    band.push(user->features[a], &user->weights[a]);
    ASSERT_EQ(full.bestExpertFrame(), band.bestExpertFrame()) << "frame " << a;
    const JointCosts f = full.costs(), b = band.costs();
    for (std::size_t i = 1; i < kJointCount; ++i) ASSERT_NEAR(f[i], b[i], 1e-6f) << a << " " << i;
  }
  const JointCosts f = full.closedCosts(), b = band.closedCosts();
  for (std::size_t i = 1; i < kJointCount; ++i) EXPECT_NEAR(f[i], b[i], 1e-5f) << jointName(i);
}

// The shared path on the full grid, written out cell by cell from idtw.hpp's definition (single
// precision, the same operations in the same order as the bank: the weighted local cost with its
// dead zone, the total with its 5 % tie break summed as the same tree, the predecessor with the
// lowest total, ties to the diagonal, then the user's step). Per user frame: D_i at the best cell
// and that cell.
struct Recordings {
  const std::vector<JointDirections>& user;
  const std::vector<JointWeights>& userW;
  const std::vector<JointDirections>& expert;
  const std::vector<JointWeights>& expertW;
  const JointCosts& tau;
};

// c_l(a, b) per lane l (joint l + 1), and in the last lane the total the path is chosen on.
std::array<float, kJointCount> referenceLocalCost(const Recordings& r, std::size_t a,
                                                  std::size_t b) {
  constexpr std::size_t L = kJointCount;
  std::array<float, L> c{}, t{};
  for (std::size_t l = 0; l + 1 < L; ++l) {
    const Vec3& u = r.user[a][l + 1];
    const Vec3& e = r.expert[b][l + 1];
    const float dx = u.x() - e.x(), dy = u.y() - e.y(), dz = u.z() - e.z();
    const float d = std::sqrt(dx * dx + dy * dy + dz * dz);
    const float w =
        std::clamp(r.userW[a][l + 1], 0.0f, 1.0f) * std::clamp(r.expertW[b][l + 1], 0.0f, 1.0f);
    c[l] = w * std::max(0.0f, d - std::max(0.0f, r.tau[l + 1]));
    t[l] = c[l] + 0.05f * w * d;
  }
  for (std::size_t l = 0; l < 8; ++l) t[l] += t[l + 8];
  for (std::size_t l = 0; l < 4; ++l) t[l] += t[l + 16];
  for (std::size_t l = 0; l < 4; ++l) t[l] += t[l + 4];
  c[L - 1] = (t[0] + t[2]) + (t[1] + t[3]);
  return c;
}

struct SharedReference {
  std::vector<JointCosts> costs;
  std::vector<std::size_t> best;
};
SharedReference sharedReference(const std::vector<JointDirections>& user,
                                const std::vector<JointWeights>& userW,
                                const std::vector<JointDirections>& expert,
                                const std::vector<JointWeights>& expertW, const JointCosts& tau) {
  constexpr std::size_t L = kJointCount;
  const float inf = std::numeric_limits<float>::infinity();
  const std::size_t n = user.size(), m = expert.size();
  const Recordings rec{user, userW, expert, expertW, tau};
  std::vector<std::array<float, L>> prev(m), cur(m);
  for (auto& r : prev) r.fill(inf);
  std::array<float, L> origin{};  // the virtual G(0, 0) = 0
  JointWeights summed{};
  SharedReference out;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t i = 1; i < L; ++i) summed[i] += std::clamp(userW[a][i], 0.0f, 1.0f);
    float bestTotal = inf;
    std::size_t best = 0;
    for (std::size_t b = 0; b < m; ++b) {
      const std::array<float, L> c = referenceLocalCost(rec, a, b);
      std::array<float, L> none;
      none.fill(inf);
      const std::array<float, L>& diag = b > 0 ? prev[b - 1] : (a == 0 ? origin : none);
      const std::array<float, L>& up = prev[b];
      const std::array<float, L>& left = b > 0 ? cur[b - 1] : none;
      const std::array<float, L>* pred = &diag;
      if (up[L - 1] < (*pred)[L - 1]) pred = &up;
      if (left[L - 1] < (*pred)[L - 1]) pred = &left;
      for (std::size_t l = 0; l < L; ++l) cur[b][l] = c[l] + (*pred)[l];
      if (cur[b][L - 1] < bestTotal) {
        bestTotal = cur[b][L - 1];
        best = b;
      }
    }
    JointCosts d{};
    for (std::size_t l = 0; l + 1 < L; ++l) {
      const float w = summed[l + 1];
      d[l + 1] = w > 0 && std::isfinite(cur[best][l]) ? cur[best][l] / w : 0.0f;
    }
    out.costs.push_back(d);
    out.best.push_back(best);
    std::swap(prev, cur);
  }
  return out;
}

// The full-width shared update (vectorised, the predecessor chosen on registers) gives the
// reference's values exactly, frame by frame, on realistic motion with noise-floor plateaus and
// on random confidences (Inferred and lost joints).
TEST(IdtwShared, FullWidthEqualsTheCellByCellDefinitionExactly) {
  auto expert = routineFeatures(perform(marching, 180));
  auto user = wobblingMarcher(150, 1.62f, 0.04f);
  ASSERT_TRUE(expert && user);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pick(0, 9);
  for (auto* w : {&expert->weights, &user->weights}) {
    for (JointWeights& f : *w) {
      for (std::size_t i = 1; i < kJointCount; ++i) {
        const int p = pick(rng);
        if (p == 0) f[i] = 0.0f;
        if (p == 1) f[i] = kInferredWeight;
      }
    }
  }
  const JointCosts tau = deadZone(user->noise, expert->noise);
  const SharedReference ref =
      sharedReference(user->features, user->weights, expert->features, expert->weights, tau);
  IdtwBank bank;
  ASSERT_TRUE(bank.configure(180, 0, WarpPath::Shared));
  ASSERT_TRUE(bank.setExpert(expert->features, expert->weights));
  bank.setDeadZone(tau);
  for (std::size_t a = 0; a < user->features.size(); ++a) {
    bank.push(user->features[a], &user->weights[a]);
    ASSERT_EQ(bank.bestExpertFrame(), ref.best[a]) << "frame " << a;
    ASSERT_EQ(bank.costs(), ref.costs[a]) << "frame " << a;
  }
}

// The closed path on the full grid from the same definition, traced back from (N, M) with the
// same choices (the lowest total, ties to the diagonal, then the user's step), and along it, per
// joint, the mean cost over the cells that `moving` marks, as a cost per user frame (idtw.hpp).
JointCosts referenceOverMovement(const Recordings& r, const std::vector<JointCosts>& moving) {
  constexpr std::size_t L = kJointCount;
  const float inf = std::numeric_limits<float>::infinity();
  const std::size_t n = r.user.size(), m = r.expert.size();
  std::vector<float> total(n * m);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < m; ++b) {
      const float diag = a > 0 && b > 0 ? total[(a - 1) * m + b - 1] : (a == 0 && b == 0 ? 0 : inf);
      const float up = a > 0 ? total[(a - 1) * m + b] : inf;
      const float left = b > 0 ? total[a * m + b - 1] : inf;
      float pred = diag;
      if (up < pred) pred = up;
      if (left < pred) pred = left;
      total[a * m + b] = referenceLocalCost(r, a, b)[L - 1] + pred;
    }
  }
  std::array<double, L> movingCost{}, movingWeight{}, weight{}, userWeight{};
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t i = 1; i < L; ++i) userWeight[i] += std::clamp(r.userW[a][i], 0.0f, 1.0f);
  std::size_t a = n - 1, b = m - 1;
  for (;;) {
    const std::array<float, L> c = referenceLocalCost(r, a, b);
    for (std::size_t i = 1; i < L; ++i) {
      const float w = std::clamp(r.userW[a][i], 0.0f, 1.0f);
      movingCost[i] += moving[b][i] * c[i - 1];
      movingWeight[i] += moving[b][i] * w;
      weight[i] += w;
    }
    if (a == 0 && b == 0) break;
    const float diag = a > 0 && b > 0 ? total[(a - 1) * m + b - 1] : inf;
    const float up = a > 0 ? total[(a - 1) * m + b] : inf;
    const float left = b > 0 ? total[a * m + b - 1] : inf;
    if (left < std::min(diag, up) || (a == 0)) {
      --b;
    } else if (up < diag || b == 0) {
      --a;
    } else {
      --a;
      --b;
    }
  }
  JointCosts out{};
  for (std::size_t i = 1; i < L; ++i) {
    if (movingWeight[i] > 0)
      out[i] = float(movingCost[i] / movingWeight[i] * (weight[i] / userWeight[i]));
  }
  return out;
}

// Over the movement (idtw.hpp): the replay at the end follows the closed path the bank chose,
// cell for cell. With a mask over every cell it gives closedCosts(); with one over no cell, 0;
// with a mask over some expert frames, the reference's mean over the path's cells among them, on
// realistic motion with random confidences; and in the band it gives the band's closed cost.
TEST(IdtwShared, OverTheMovementIsTheClosedPathsMeanOverTheMovingCells) {
  auto expert = routineFeatures(perform(marching, 120));
  auto user = wobblingMarcher(100, 1.62f, 0.04f);
  ASSERT_TRUE(expert && user);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(0, 9);
  for (JointWeights& f : user->weights)
    for (std::size_t i = 1; i < kJointCount; ++i)
      if (pick(rng) == 0) f[i] = kInferredWeight;
  const JointCosts tau = deadZone(user->noise, expert->noise);
  // Joint 1: every frame; joint 2: none; the others: the expert frames of a random third.
  std::vector<JointCosts> moving(expert->features.size());
  for (JointCosts& f : moving) {
    for (std::size_t i = 1; i < kJointCount; ++i) f[i] = pick(rng) < 3 ? 1.0f : 0.0f;
    f[1] = 1.0f;
    f[2] = 0.0f;
  }
  const Recordings rec{user->features, user->weights, expert->features, expert->weights, tau};
  const JointCosts ref = referenceOverMovement(rec, moving);
  for (std::size_t window : {std::size_t{0}, std::size_t{61}}) {
    IdtwBank bank;
    ASSERT_TRUE(bank.configure(120, window, WarpPath::Shared));
    ASSERT_TRUE(bank.setExpert(expert->features, expert->weights));
    bank.setDeadZone(tau);
    for (std::size_t a = 0; a < user->features.size(); ++a)
      bank.push(user->features[a], &user->weights[a]);
    JointCosts over{}, share{};
    ASSERT_TRUE(bank.closedMovementCosts(moving, over, share));
    const JointCosts closed = bank.closedCosts();
    EXPECT_NEAR(over[1], closed[1], 1e-6f * closed[1] + 1e-9f) << "window " << window;
    EXPECT_FLOAT_EQ(share[1], 1.0f);
    EXPECT_EQ(over[2], 0.0f);
    EXPECT_EQ(share[2], 0.0f);
    if (window == 0) {  // the reference is the full grid
      for (std::size_t i = 3; i < kJointCount; ++i) {
        EXPECT_NEAR(over[i], ref[i], 1e-5f * ref[i] + 1e-7f) << jointName(i);
        EXPECT_GT(share[i], 0.0f) << jointName(i);
        EXPECT_LT(share[i], 1.0f) << jointName(i);
      }
    }
  }
  // The band's path ends by horizontal steps from the band's end: a user who stops half way.
  IdtwBank half;
  ASSERT_TRUE(half.configure(120, 31, WarpPath::Shared));
  ASSERT_TRUE(half.setExpert(expert->features, expert->weights));
  for (std::size_t a = 0; a < 50; ++a) half.push(expert->features[a], &expert->weights[a]);
  std::vector<JointCosts> all(moving.size());
  for (JointCosts& f : all) f.fill(1.0f);
  JointCosts over{}, share{};
  ASSERT_TRUE(half.closedMovementCosts(all, over, share));
  const JointCosts closed = half.closedCosts();
  EXPECT_GT(sessionCost(closed), 0.1f);
  for (std::size_t i = 1; i < kJointCount; ++i)
    EXPECT_NEAR(over[i], closed[i], 1e-6f * closed[i] + 1e-9f) << jointName(i);
}

// The bare costs (idtw.hpp): along the closed path, the cost with the noise floor alone as the
// dead zone. Without a tolerance they are the closed costs; with a tolerance wider than any
// difference of unit directions the closed costs are 0 and the bare ones are not.
TEST(IdtwShared, TheBareCostsAreTheClosedPathsCostWithoutTheTolerance) {
  auto expert = routineFeatures(perform(marching, 120));
  auto user = wobblingMarcher(100, 1.62f, 0.04f);
  ASSERT_TRUE(expert && user);
  const JointCosts tau = deadZone(user->noise, expert->noise);
  std::vector<JointCosts> moving(expert->features.size());
  for (std::size_t b = 0; b < moving.size(); ++b) moving[b].fill(b % 3 == 0 ? 1.0f : 0.0f);
  std::vector<JointCosts> wide(expert->features.size());
  for (JointCosts& f : wide) f.fill(3.0f);
  for (bool tolerated : {false, true}) {
    IdtwBank bank;
    ASSERT_TRUE(bank.configure(120, 0, WarpPath::Shared));
    ASSERT_TRUE(bank.setExpert(expert->features, expert->weights,
                               tolerated ? std::span<const JointCosts>(wide)
                                         : std::span<const JointCosts>{}));
    bank.setDeadZone(tau);
    for (std::size_t a = 0; a < user->features.size(); ++a)
      bank.push(user->features[a], &user->weights[a]);
    JointCosts over{}, share{};
    IdtwBank::BareCosts bare;
    ASSERT_TRUE(bank.closedMovementCosts(moving, over, share, &bare));
    const JointCosts closed = bank.closedCosts();
    if (!tolerated) {
      for (std::size_t i = 1; i < kJointCount; ++i) {
        EXPECT_NEAR(bare.whole[i], closed[i], 1e-5f * closed[i] + 1e-7f) << jointName(i);
        EXPECT_NEAR(bare.overMovement[i], over[i], 1e-5f * over[i] + 1e-7f) << jointName(i);
      }
    } else {
      EXPECT_EQ(sessionCost(closed), 0.0f);
      EXPECT_GT(sessionCost(bare.whole), 0.005f);
      EXPECT_GT(sessionCost(bare.overMovement), 0.005f);
    }
  }
}

// The replay needs every frame of the session: one longer than the frames kept is refused (the
// grader then grades over the whole path only), and nothing is read past the storage.
TEST(IdtwShared, OverTheMovementRefusesASessionLongerThanTheFramesKept) {
  const auto expert = features(perform(armRaise, 40));
  IdtwBank bank;
  ASSERT_TRUE(bank.configure(40, 0, WarpPath::Shared, 30));
  ASSERT_TRUE(bank.setExpert(expert));
  const std::vector<JointCosts> moving(40, [] {
    JointCosts all;
    all.fill(1.0f);
    return all;
  }());
  JointCosts over{}, share{};
  for (std::size_t a = 0; a < 30; ++a) bank.push(expert[a]);
  EXPECT_TRUE(bank.closedMovementCosts(moving, over, share));
  bank.push(expert[30]);
  EXPECT_FALSE(bank.closedMovementCosts(moving, over, share));
  EXPECT_EQ(over, JointCosts{});
}

// Closed at the expert's end: a user who stops half way owes the rest; the open end does not.
TEST(IdtwShared, StoppingHalfWayCostsAtTheClosedEndOnly) {
  const auto expert = features(perform(armRaise, 150));
  IdtwBank bank;
  ASSERT_TRUE(bank.configure(150, 0, WarpPath::Shared));
  ASSERT_TRUE(bank.setExpert(expert));
  for (std::size_t a = 0; a < 75; ++a) bank.push(expert[a]);  // the first half, perfectly
  EXPECT_NEAR(sessionCost(bank.costs()), 0.0f, 1e-6f);
  EXPECT_EQ(bank.bestExpertFrame(), 74u);
  EXPECT_GT(sessionCost(bank.closedCosts()), 0.1f);
}

}  // namespace
}  // namespace tandem
