#include "core/voting.hpp"

#include <random>

#include <gtest/gtest.h>

#include "synthetic_person.hpp"

namespace tandem {
namespace {

using test::armRaise;
using test::perform;
using test::PoseAngles;
using test::posePerson;

LimbLengths lengthsOf(const Skeleton& s) {
  LimbLengths l{};
  for (std::size_t j = 1; j < kJointCount; ++j) {
    l[j] = (s[j] - s[static_cast<std::size_t>(parentOf(j))]).norm();
  }
  return l;
}

TEST(Voting, SelfOcclusionDistanceSkipsTheJointItselfAndItsNeighbours) {
  Skeleton s = posePerson(PoseAngles{});
  std::array<float, kJointCount> d{};
  selfOcclusionDistances(s, d);
  // The elbow's nearest non-neighbour is not its own wrist or shoulder; move the hand onto the
  // hip and the hand's distance collapses.
  s.position[index(Joint::HandRight)] = s[index(Joint::HipRight)] + Vec3(0.01f, 0, 0);
  selfOcclusionDistances(s, d);
  EXPECT_NEAR(d[index(Joint::HandRight)], 1e-4f, 1e-6f);
  EXPECT_GT(d[index(Joint::Head)], 0.01f);
}

// Eq. 1 on a skeleton whose joints are all far apart but two: the left hand brought 5 cm from
// its own wrist (connected: excluded) and 7 cm from the left hip (not connected: counted), so
// the hand's d is exactly the squared hand-hip distance, and the wrist's its distance to the hip.
TEST(Voting, SelfOcclusionDistanceIsTheNearestUnconnectedJointsExactSquaredDistance) {
  Skeleton s;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    s.position[j] = Vec3(float(j) * 1.0f, 0, 0);  // a metre apart
    s.state[j] = TrackingState::Tracked;
  }
  const std::size_t hand = index(Joint::HandLeft), wrist = index(Joint::WristLeft),
                    hip = index(Joint::HipLeft);
  s.position[hip] = Vec3(50, 0, 0);
  s.position[wrist] = s[hip] + Vec3(0, 0.12f, 0);
  s.position[hand] = s[hip] + Vec3(0, 0.07f, 0);  // 5 cm from its wrist, 7 cm from the hip
  std::array<float, kJointCount> d{};
  selfOcclusionDistances(s, d);
  EXPECT_FLOAT_EQ(d[hand], (s[hand] - s[hip]).squaredNorm());
  EXPECT_FLOAT_EQ(d[wrist], (s[wrist] - s[hip]).squaredNorm());
  // A NotTracked joint is no neighbour: the hip not tracked, the hand's nearest is 1 m or more.
  s.state[hip] = TrackingState::NotTracked;
  selfOcclusionDistances(s, d);
  EXPECT_GE(d[hand], 1.0f);
}

TEST(Voting, AFarInferredJointCannotOutvoteATrackedOne) {
  const Skeleton truth = posePerson(PoseAngles{});
  Skeleton a = truth, b = truth;
  // Sensor A tracks the right hand beside the hip (8 cm: close to the body, small d); sensor B's
  // Inferred guess lies a metre away from everything (a huge d in eq. 1).
  const std::size_t hand = index(Joint::HandRight);
  a.position[hand] = truth[index(Joint::HipRight)] + Vec3(0.08f, 0, 0);
  b.position[hand] = truth[index(Joint::HipRight)] + Vec3(1.2f, 0.3f, 0);
  b.state[hand] = TrackingState::Inferred;
  VotingSolver v;
  v.configure(2, lengthsOf(truth));
  const Skeleton both[2] = {a, b};
  v.vote(both);
  EXPECT_GT(v.weight(0, hand), 0.99f);  // theta's 9:1, fourth power: 6561:1 at equal d
  // Without the clamp eq. 2-4 would have given B the vote.
  std::array<float, kJointCount> da{}, db{};
  selfOcclusionDistances(a, da);
  selfOcclusionDistances(b, db);
  EXPECT_GT(db[hand] * 0.1f, da[hand] * 0.9f);
}

TEST(Voting, WeightsFollowSteps1To4) {
  const Skeleton truth = posePerson(PoseAngles{});
  Skeleton a = truth, b = truth;
  // Sensor A tracks the right hand clear of the body; sensor B reports it (Inferred) on the hip.
  b.position[index(Joint::HandRight)] = truth[index(Joint::HipRight)] + Vec3(0.02f, 0, 0);
  b.state[index(Joint::HandRight)] = TrackingState::Inferred;
  VotingSolver v;
  v.configure(2, lengthsOf(truth));
  const Skeleton both[2] = {a, b};
  v.vote(both);

  std::array<float, kJointCount> da{}, db{};
  selfOcclusionDistances(a, da);
  selfOcclusionDistances(b, db);
  const std::size_t i = index(Joint::HandRight);
  const float wa = da[i] / (da[i] + db[i]) * 0.9f, wb = db[i] / (da[i] + db[i]) * 0.1f;
  const float expectedA = std::pow(wa, 4.0f) / (std::pow(wa, 4.0f) + std::pow(wb, 4.0f));
  EXPECT_NEAR(v.weight(0, i), expectedA, 1e-6f);
  EXPECT_NEAR(v.weight(1, i), 1.0f - expectedA, 1e-6f);
  EXPECT_GT(v.weight(0, i), 0.999f);
  // Both tracked and both clear of the body: weights near a half each.
  const std::size_t head = index(Joint::Head);
  EXPECT_NEAR(v.weight(0, head), 0.5f, 0.05f);
}

TEST(Voting, DualSensorsRepairAJointOneSensorSnappedOntoTheBody) {
  const Skeleton truth = posePerson(armRaise(0.3f));
  Skeleton a = truth, b = truth;
  // Sensor A says Tracked but puts the right wrist and hand onto the thigh (self-occlusion).
  a.position[index(Joint::WristRight)] = truth[index(Joint::HipRight)] + Vec3(0.03f, -0.1f, -0.05f);
  a.position[index(Joint::HandRight)] = truth[index(Joint::HipRight)] + Vec3(0.03f, -0.15f, -0.05f);
  VotingSolver v;
  v.configure(2, lengthsOf(truth));
  const Skeleton both[2] = {a, b};
  const Skeleton& voted = v.vote(both);
  EXPECT_LT((voted[index(Joint::WristRight)] - truth[index(Joint::WristRight)]).norm(), 0.02f);
  EXPECT_LT((voted[index(Joint::HandRight)] - truth[index(Joint::HandRight)]).norm(), 0.02f);
}

TEST(Voting, VotedSkeletonKeepsTheCalibratedLimbLengths) {
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0, 0.02f);
  const auto frames = perform(armRaise, 60);
  const LimbLengths lengths = lengthsOf(frames[0]);
  VotingSolver v;
  v.configure(2, lengths);
  for (const Skeleton& truth : frames) {
    Skeleton s[2] = {truth, truth};
    for (auto& sk : s) {
      for (auto& p : sk.position) p += Vec3(noise(rng), noise(rng), noise(rng));
    }
    const Skeleton& voted = v.vote(s);
    for (std::size_t j = 1; j < kJointCount; ++j) {
      const auto p = static_cast<std::size_t>(parentOf(j));
      ASSERT_NEAR((voted[j] - voted[p]).norm(), lengths[j], 1e-4f) << jointName(j);
    }
  }
}

TEST(Voting, AJointNobodyReportsKeepsItsDirectionFromTheMovedParentAndIsInferred) {
  const Skeleton truth = posePerson(PoseAngles{});
  const LimbLengths lengths = lengthsOf(truth);
  VotingSolver v;
  v.configure(2, lengths);
  const std::size_t knee = index(Joint::KneeLeft), hip = index(Joint::HipLeft);
  const Skeleton first[2] = {truth, truth};
  const Skeleton& once = v.vote(first);
  const Vec3 thigh = (once[knee] - once[hip]).normalized();
  // The person steps 20 cm to the side; the knee is lost by both sensors.
  Skeleton lost = truth;
  for (auto& p : lost.position) p += Vec3(0.2f, 0, 0);
  lost.state[knee] = TrackingState::NotTracked;
  lost.position[knee] = Vec3::Zero();
  const Skeleton second[2] = {lost, lost};
  const Skeleton& voted = v.vote(second);
  EXPECT_EQ(v.weight(0, knee), 0.0f);
  EXPECT_EQ(voted.state[knee], TrackingState::Inferred);
  EXPECT_NEAR((voted[knee] - voted[hip]).norm(), lengths[knee], 1e-5f);  // the limb stays whole
  EXPECT_GT((voted[knee] - voted[hip]).normalized().dot(thigh), 0.99999f);
  EXPECT_LT((voted[knee] - (truth[knee] + Vec3(0.2f, 0, 0))).norm(), 1e-4f);
}

// Neither sensor tracks the right elbow. Sensor A's guess lies beside the waist, between its
// Tracked shoulder and wrist; sensor B's lies off to the side, clear of the body (eq. 1's larger
// d), with B's wrist a guess too. Eq. 1-4 alone give B the vote; the better-founded guess, A's,
// takes it.
TEST(Voting, AJointNoSensorTracksTakesTheGuessBetweenSeenNeighbours) {
  const Skeleton truth = posePerson(PoseAngles{});  // arms hanging: the elbow beside the waist
  const std::size_t elbow = index(Joint::ElbowRight), wrist = index(Joint::WristRight);
  Skeleton a = truth, b = truth;
  a.position[elbow] = truth[elbow] + Vec3(0.02f, 0, 0);
  a.state[elbow] = TrackingState::Inferred;
  Vec3 outwards = truth[elbow] - truth[index(Joint::Spine)];
  outwards.y() = 0;
  b.position[elbow] = truth[elbow] + outwards.normalized() * 0.25f;
  b.state[elbow] = b.state[wrist] = TrackingState::Inferred;
  EXPECT_EQ(guessFoundation(a, elbow), 2);
  EXPECT_EQ(guessFoundation(b, elbow), 1);
  std::array<float, kJointCount> da{}, db{};
  selfOcclusionDistances(a, da);
  selfOcclusionDistances(b, db);
  ASSERT_GT(std::min(db[elbow], kOcclusionClearM * kOcclusionClearM), da[elbow]);  // B's d wins
  VotingSolver v;
  v.configure(2, lengthsOf(truth));
  const Skeleton both[2] = {a, b};
  const Skeleton& voted = v.vote(both);
  EXPECT_EQ(v.weight(0, elbow), 1.0f);
  EXPECT_EQ(v.weight(1, elbow), 0.0f);
  EXPECT_EQ(voted.state[elbow], TrackingState::Inferred);
  EXPECT_LT((voted[elbow] - truth[elbow]).norm(), 0.03f);
  // Equally founded guesses (B's wrist seen again) share the vote by eq. 1-4 as before: B's d.
  b.state[wrist] = TrackingState::Tracked;
  const Skeleton equal[2] = {a, b};
  v.vote(equal);
  EXPECT_GT(v.weight(1, elbow), 0.5f);
}

TEST(Voting, OneSensorIsItsOwnVote) {
  const Skeleton truth = posePerson(armRaise(0.4f));
  VotingSolver v;
  v.configure(1, lengthsOf(truth));
  const Skeleton& voted = v.vote(std::span(&truth, 1));
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_LT((voted[j] - truth[j]).norm(), 1e-5f) << jointName(j);
    EXPECT_EQ(voted.state[j], TrackingState::Tracked);
  }
}

TEST(VotingSqp, AgreesWithTheClosedFormMinimum) {
  // Random per-joint problems in which the highest-weight sensor reports a point on the near half
  // of the sphere (as voting produces them: the power of 4 makes that sensor dominate the mean).
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1), w(0, 1);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 c(u(rng), u(rng), u(rng));
    const float r = 0.05f + 0.4f * w(rng);
    const Vec3 p[2] = {c + Vec3(u(rng), u(rng), u(rng)) * 0.6f,
                       c + Vec3(u(rng), u(rng), u(rng)) * 0.6f};
    float a = w(rng);
    const float wts[2] = {a, 1 - a};
    const Vec3 m = wts[0] * p[0] + wts[1] * p[1];
    const Vec3& start = wts[0] >= wts[1] ? p[0] : p[1];
    if ((start - c).dot(m - c) <= 0.05f * (start - c).norm() * (m - c).norm()) continue;
    const Vec3 closed = closestOnSphere(m, c, r, start - c);
    const SphereSolution sqp = sqpOnSphere(p, wts, c, r, start, 1e-4f, 50);
    ASSERT_LT((sqp.position - closed).norm(), 1e-4f) << "problem " << k;
    ASSERT_LE(sqp.iterations, 50);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(VotingSqp, WholeSkeletonSqpEqualsTheClosedFormOnRealisticFrames) {
  std::mt19937 rng(2);
  std::normal_distribution<float> noise(0, 0.015f);
  const auto frames = perform(armRaise, 90);
  VotingOptions sqp;
  sqp.solve = VotingSolve::Sqp;
  VotingSolver a, b;
  a.configure(2, lengthsOf(frames[0]));
  b.configure(2, lengthsOf(frames[0]), sqp);
  for (const Skeleton& truth : frames) {
    Skeleton s[2] = {truth, truth};
    for (auto& sk : s) {
      for (auto& p : sk.position) p += Vec3(noise(rng), noise(rng), noise(rng));
    }
    const Skeleton closed = a.vote(s);
    const Skeleton& iterative = b.vote(s);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      ASSERT_LT((closed[j] - iterative[j]).norm(), 2e-4f) << jointName(j);
    }
  }
}

// The paper's claim (II-A): started from the previous frame's vote, SQP can converge to the
// maximum on the sphere; started from the highest-weight sensor's report it does not.
TEST(VotingSqp, PreviousVoteStartCanEndAtTheMaximumThePapersStartDoesNot) {
  PoseAngles up;
  up.rightArmRaise = 2.9f;  // right arm straight up
  up.rightElbow = 0.0f;
  PoseAngles down;
  down.rightArmRaise = 0.05f;  // the next frame: down (a fast swing or a tracking glitch before)
  down.rightElbow = 0.0f;
  const Skeleton a = posePerson(up), b = posePerson(down);
  const LimbLengths lengths = lengthsOf(a);
  const std::size_t wrist = index(Joint::WristRight), elbow = index(Joint::ElbowRight);

  std::size_t fallbacks = 0;
  auto run = [&](SqpStart start, bool fallback) {
    VotingOptions o;
    o.solve = VotingSolve::Sqp;
    o.sqpStart = start;
    o.sqpFallback = fallback;
    VotingSolver v;
    v.configure(2, lengths, o);
    const Skeleton first[2] = {a, a};
    v.vote(first);
    const Skeleton second[2] = {b, b};
    Skeleton out = v.vote(second);
    fallbacks = v.sqpFallbacks();
    return out;
  };

  const Skeleton paper = run(SqpStart::HighestWeightSensor, false);
  EXPECT_LT((paper[wrist] - b[wrist]).norm(), 1e-3f);

  // The check catches the maximum and falls back to the closed form: the minimum again.
  const Skeleton checked = run(SqpStart::PreviousVote, true);
  EXPECT_LT((checked[wrist] - b[wrist]).norm(), 1e-3f);
  EXPECT_GE(fallbacks, 1u);

  const Skeleton previous = run(SqpStart::PreviousVote, false);
  // The forearm points away from where both sensors saw it: the far side of the sphere around
  // the voted elbow, i.e. the maximum of the objective.
  const Vec3 reportedDir = (b[wrist] - previous[elbow]).normalized();
  const Vec3 votedDir = (previous[wrist] - previous[elbow]).normalized();
  EXPECT_LT(votedDir.dot(reportedDir), -0.99f);
  EXPECT_GT((previous[wrist] - b[wrist]).norm(), 1.8f * lengths[wrist]);
}

}  // namespace
}  // namespace tandem
