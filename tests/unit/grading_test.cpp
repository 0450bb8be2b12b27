#include "core/grading.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "synthetic_person.hpp"

namespace tandem {
namespace {

using test::armRaise;
using test::perform;
using test::PoseAngles;

TEST(LimbScores, FollowPaperEquation6WithRootCostZero) {
  JointCosts d{};
  d[index(Joint::ElbowLeft)] = 0.02f;
  d[index(Joint::WristLeft)] = 0.10f;
  d[index(Joint::KneeRight)] = 0.01f;
  const Sensitivity nu = paperSensitivity();
  LimbScores z{};
  limbScores(d, nu, z);
  const std::size_t forearm = index(Joint::WristLeft) - 1;
  EXPECT_FLOAT_EQ(z[forearm], std::exp(-(10.0f * 0.10f + 10.0f * 0.02f) / 2));
  const std::size_t thigh = index(Joint::KneeRight) - 1;
  EXPECT_FLOAT_EQ(z[thigh], std::exp(-(30.0f * 0.01f + 30.0f * 0.0f) / 2));
  EXPECT_FLOAT_EQ(z[index(Joint::Spine) - 1], 1.0f);  // both ends cost nothing, root included
  EXPECT_FLOAT_EQ(sessionCost(d), 0.13f);
  EXPECT_EQ(worstLimb(z), forearm);
}

TEST(LimbScores, PaperSensitivityIsTenAboveTheHipsAndThirtyBelow) {
  const Sensitivity nu = paperSensitivity();
  EXPECT_EQ(nu[index(Joint::Head)], 10.0f);
  EXPECT_EQ(nu[index(Joint::Spine)], 10.0f);
  EXPECT_EQ(nu[index(Joint::HandRight)], 10.0f);
  EXPECT_EQ(nu[index(Joint::HipLeft)], 30.0f);
  EXPECT_EQ(nu[index(Joint::FootRight)], 30.0f);
}

// The product's default (limb_scores.hpp): the spine is as strict as the hips and legs, the head
// and the arms keep the paper's 10.
TEST(LimbScores, ProductSensitivityIsStrictOnTheBodysAxis) {
  const Sensitivity nu = defaultSensitivity();
  EXPECT_EQ(nu[index(Joint::Spine)], 30.0f);
  EXPECT_EQ(nu[index(Joint::ShoulderCenter)], 30.0f);
  EXPECT_EQ(nu[index(Joint::Head)], 10.0f);
  EXPECT_EQ(nu[index(Joint::ElbowLeft)], 10.0f);
  EXPECT_EQ(nu[index(Joint::HandRight)], 10.0f);
  EXPECT_EQ(nu[index(Joint::HipLeft)], 30.0f);
  EXPECT_EQ(nu[index(Joint::FootRight)], 30.0f);
}

TEST(Grading, ALimbMovedWrongLowersThatLimbsScoreAndNotTheOthers) {
  const auto expert = perform(armRaise, 150);
  // The same routine by a smaller person, but the left elbow stays bent throughout.
  const auto user = perform(
      [](float t) {
        PoseAngles a = armRaise(t);
        a.leftElbow = 1.4f;
        return a;
      },
      130, 1.62f);
  auto r = gradeRecording(expert, user);
  ASSERT_TRUE(r) << r.error().message;
  const std::size_t forearm = index(Joint::WristLeft) - 1;
  const std::size_t hand = index(Joint::HandLeft) - 1;
  EXPECT_LT(r->limbScores[forearm], 0.6f);
  for (std::size_t limb = 0; limb < kLimbCount; ++limb) {
    if (limb == forearm || limb == hand) continue;
    EXPECT_GT(r->limbScores[limb], 0.9f) << limbName(limb);
  }
  EXPECT_EQ(r->frames, 130u);
}

// A leg the arm raise keeps still, held bent throughout (a person's own stance): the shin is
// still coloured by its full cost, while the session cost that ranks sessions counts it
// kStillLegRankWeight (a still limb of the upper body: kStillLimbRankWeight).
TEST(Grading, ALimbTheExerciseKeepsStillCountsLessInTheSessionCostOnly) {
  const auto expert = perform(armRaise, 150);
  const auto user = perform(
      [](float t) {
        PoseAngles a = armRaise(t);
        a.leftKnee = 0.6f;
        return a;
      },
      130, 1.62f);
  auto r = gradeRecording(expert, user);
  ASSERT_TRUE(r) << r.error().message;
  const std::size_t shin = index(Joint::AnkleLeft) - 1;
  EXPECT_EQ(worstLimb(r->limbScores), shin) << limbName(worstLimb(r->limbScores));
  EXPECT_LT(r->limbScores[shin], 0.9f);
  const float full = sessionCost(r->jointCosts) - r->jointCosts[index(Joint::HipRight)];
  EXPECT_LT(r->sessionCost, (kStillLegRankWeight + 0.25f) * full);
  EXPECT_GT(r->sessionCost, 0.5f * kStillLegRankWeight * full);
  const std::size_t ankle = index(Joint::AnkleLeft);
  EXPECT_GT(r->jointCosts[ankle], 0.3f);
  EXPECT_NEAR(r->rankingCosts[ankle], kStillLegRankWeight * r->jointCosts[ankle], 0.01f);
  EXPECT_NEAR(sessionCost(r->rankingCosts), r->sessionCost, 1e-5f);  // its terms, per joint
}

// The same bent still leg, its knee and ankle reported Inferred in half of the frames (the SDK
// guessing a leg it cannot see): its colour is the same, while the ranking counts only the frames
// whose two ends were reported Tracked. A moved limb's inferred frames (the bent arm's elbow)
// still count.
TEST(Grading, AStillLimbCountsInTheRankingOnlyWhereTheSensorReportedItTracked) {
  const auto expert = perform(armRaise, 150);
  const auto bentLeg = [](float t) {
    PoseAngles a = armRaise(t);
    a.leftKnee = 0.6f;
    a.leftElbow = 1.4f;
    return a;
  };
  const auto seen = perform(bentLeg, 130, 1.62f);
  auto guessed = seen;
  for (std::size_t k = 0; k < guessed.size(); k += 2) {
    for (Joint j : {Joint::KneeLeft, Joint::AnkleLeft, Joint::ElbowLeft})
      guessed[k].state[index(j)] = TrackingState::Inferred;
  }
  auto tracked = gradeRecording(expert, seen);
  auto inferred = gradeRecording(expert, guessed);
  ASSERT_TRUE(tracked) << tracked.error().message;
  ASSERT_TRUE(inferred) << inferred.error().message;
  const std::size_t ankle = index(Joint::AnkleLeft), knee = index(Joint::KneeLeft);
  const std::size_t forearm = index(Joint::WristLeft);
  ASSERT_GT(tracked->rankingCosts[ankle], 0.02f);
  EXPECT_NEAR(inferred->jointCosts[ankle], tracked->jointCosts[ankle],
              0.1f * tracked->jointCosts[ankle]);
  // Half of the frames (the 65 of 130 at even indices) were reported Inferred.
  for (std::size_t i : {ankle, knee}) {
    EXPECT_NEAR(tracked->rankingCosts[i], kStillLegRankWeight * tracked->jointCosts[i],
                0.02f * tracked->rankingCosts[i]) << jointName(i);
    EXPECT_NEAR(inferred->rankingCosts[i], 0.5f * kStillLegRankWeight * inferred->jointCosts[i],
                0.02f * inferred->rankingCosts[i]) << jointName(i);
  }
  EXPECT_LT(inferred->sessionCost, tracked->sessionCost);
  // The raised arm's forearm (held bent), moved by the exercise, keeps its inferred frames.
  ASSERT_GT(tracked->rankingCosts[forearm], 0.1f);
  EXPECT_GT(inferred->rankingCosts[forearm], 0.8f * tracked->rankingCosts[forearm]);
}

TEST(Grading, DifferentSensorPlacementsCompareThroughTheBodyFrame) {
  const auto expert = perform(armRaise, 150);
  // The user is seen by a sensor turned 35 degrees and raised: same motion, other frame.
  RigidTransform placement;
  placement.rotation = Eigen::AngleAxisf(0.61f, Vec3::UnitY()).toRotationMatrix() *
                       Eigen::AngleAxisf(0.2f, Vec3::UnitX()).toRotationMatrix();
  placement.translation = Vec3(0.4f, -0.3f, 0.5f);
  auto user = perform(armRaise, 150, 1.8f);
  for (auto& s : user) s = transformed(s, placement);
  auto r = gradeRecording(expert, user);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_LT(r->sessionCost, 0.02f);
}

TEST(Grading, RefusesARecordingWithoutHips) {
  std::vector<Skeleton> empty(10);
  auto r = gradeRecording(empty, perform(armRaise, 20));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("expert"), std::string::npos);
}

// SDK-like jitter (4 mm per axis and joint, the Kinect v1 SDK's order of magnitude) on a
// recording, seeded.
std::vector<Skeleton> jittered(std::vector<Skeleton> frames, unsigned seed, float sigmaM = 0.004f) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, sigmaM);
  for (Skeleton& s : frames) {
    for (auto& p : s.position) p += Vec3(n(rng), n(rng), n(rng));
  }
  return frames;
}

// The noise floor counts only the still frames of its window (feature_noise.hpp). An expert
// who stands for 22 frames and lifts the left knee in the window's last 8: the thigh's sigma is
// that of the 22 still frames (the whole window's spread would be motion, clamped at 4x the
// typical). A mistracked frame in the middle of a still window stays counted (it is the sensor's
// noise). A window that moves from its first frame to its last (a clip of one repetition) is
// told from noise by its smoothness and keeps at most the typical value, while a noisy sensor's
// still window, whose spread is its frame-to-frame jitter, keeps its measured spread.
TEST(FeatureNoise, AMovementThatBeginsInTheStillWindowIsNotCountedAsNoise) {
  constexpr std::size_t kThighL = index(Joint::KneeLeft);
  constexpr std::size_t kForearmL = index(Joint::WristLeft);
  const FeatureNoise typical = typicalFeatureNoise();
  std::vector<Skeleton> lift;
  for (std::size_t k = 0; k < 30; ++k) {
    PoseAngles a = armRaise(0.0f);
    a.leftHip = a.leftKnee = k < 22 ? 0.0f : 0.15f * float(k - 21);  // to 1.2 rad (69 degrees)
    lift.push_back(test::posePerson(a, 1.75f, Vec3::Zero()));
  }
  lift = jittered(lift, 11);
  const FeatureNoise window = measureFeatureNoise(lift);
  const FeatureNoise still = measureFeatureNoise(std::span(lift).first(22));
  EXPECT_LE(window.sigma[kThighL], 1.2f * still.sigma[kThighL]);
  EXPECT_LT(window.sigma[kThighL], 1.5f * typical.sigma[kThighL]);

  auto standing = jittered(std::vector<Skeleton>(30, test::posePerson(armRaise(0.0f))), 12);
  const FeatureNoise clean = measureFeatureNoise(standing);
  // One mistracked frame (the knee 5 cm off) counts as noise inside the window, and is left out
  // at its end, where a movement would begin. The thigh: its clean spread lies far below the
  // 4x-typical clamp, so the frame's share shows (the jitter's values differ between libms).
  auto mistracked = standing, atTheEnd = standing;
  mistracked[12].position[kThighL] += Vec3(0.05f, 0.0f, 0.0f);
  atTheEnd[29].position[kThighL] += Vec3(0.05f, 0.0f, 0.0f);
  EXPECT_GT(measureFeatureNoise(mistracked).sigma[kThighL], 1.25f * clean.sigma[kThighL]);
  EXPECT_LT(measureFeatureNoise(atTheEnd).sigma[kThighL], 1.1f * clean.sigma[kThighL]);

  // The arm raised over the whole window (as a recording trimmed to the movement): its spread
  // is movement (it was kept, at 4x the typical, and swallowed the arm's errors).
  const auto raising = jittered(perform(armRaise, 60), 13);
  EXPECT_LE(measureFeatureNoise(std::span(raising).first(30)).sigma[kForearmL],
            typical.sigma[kForearmL]);
  // Three times the typical jitter, standing still: all of it noise, and kept.
  const auto noisy =
      jittered(std::vector<Skeleton>(30, test::posePerson(armRaise(0.0f))), 14, 0.012f);
  EXPECT_GT(measureFeatureNoise(noisy).sigma[kForearmL], 2.0f * typical.sigma[kForearmL]);
}

// Several takes of the expert: the user is graded against each; the session cost and its terms
// are the mean over the takes, the limb scores those of the nearest take, as against it alone.
TEST(Grading, AgainstSeveralTakesTheCostIsTheMeanAndTheScoresTheNearestTakes) {
  const auto raise = perform(armRaise, 150);
  const auto march = perform(test::marching, 150);
  const auto user = perform(armRaise, 120, 1.6f);
  const std::vector<std::vector<Skeleton>> takes = {march, raise};
  auto both = gradeAgainstTakes(takes, user);
  auto alone = gradeRecording(raise, user);
  auto other = gradeRecording(march, user);
  ASSERT_TRUE(both && alone && other);
  EXPECT_GT(other->sessionCost, 2.0f * alone->sessionCost);
  EXPECT_EQ(both->take, 1u);
  EXPECT_EQ(both->limbScores, alone->limbScores);
  EXPECT_EQ(both->jointCosts, alone->jointCosts);
  EXPECT_FLOAT_EQ(both->sessionCost, 0.5f * (alone->sessionCost + other->sessionCost));
  float terms = 0.0f;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    EXPECT_FLOAT_EQ(both->rankingCosts[i],
                    0.5f * (alone->rankingCosts[i] + other->rankingCosts[i]));
    terms += both->rankingCosts[i];
  }
  EXPECT_NEAR(terms, both->sessionCost, 1e-4f * both->sessionCost);
  EXPECT_FALSE(gradeAgainstTakes({}, user));
}

// The several-takes rule itself: the session cost and its terms the mean over every take added,
// the nearest the lowest session cost, a tie kept by the first; add() says when a take is the
// nearest so far (the caller keeps its joint costs).
TEST(Grading, TakeCombinerTheMeanOverTheTakesAndTheFirstOfTheNearest) {
  TakeCombiner none;
  EXPECT_EQ(none.takes(), 0u);
  EXPECT_EQ(none.sessionCost(), 0.0f);
  JointCosts a{}, b{}, c{};
  a[1] = 3.0f;
  b[1] = 1.0f;
  b[2] = 1.0f;
  c[2] = 2.0f;
  TakeCombiner takes;
  EXPECT_TRUE(takes.add(3.0f, a));   // the first is the nearest so far
  EXPECT_TRUE(takes.add(2.0f, b));   // lower
  EXPECT_FALSE(takes.add(2.0f, c));  // a tie: the first of them stays
  EXPECT_FALSE(takes.add(4.0f, a));
  EXPECT_EQ(takes.takes(), 4u);
  EXPECT_EQ(takes.nearest(), 1u);
  EXPECT_FLOAT_EQ(takes.sessionCost(), 11.0f / 4.0f);
  EXPECT_FLOAT_EQ(takes.rankingCosts()[1], 7.0f / 4.0f);
  EXPECT_FLOAT_EQ(takes.rankingCosts()[2], 3.0f / 4.0f);
  EXPECT_EQ(takes.rankingCosts()[3], 0.0f);
}

// The body's line (mid-ankles to ShoulderCenter) stands for up only with both feet on the floor
// (body_frame.hpp). A person upright on one leg with the other raised straight forward (a straight
// leg raise, 1.2 rad): the mid-ankles lie 40 cm forward and up, which tilted the frame by about
// 15 degrees; the spine keeps it upright. Standing on both feet, the line is used as before.
TEST(BodyFrame, UpIsTheSpineWhereAFootIsRaised) {
  PoseAngles raised = armRaise(0.0f);
  raised.leftHip = 1.2f;
  auto frame = bodyFrameFrom(test::posePerson(raised));
  ASSERT_TRUE(frame);
  EXPECT_GT(frame->rotation.row(1).dot(Vec3::UnitY()), std::cos(0.02f));
  PoseAngles leaning = armRaise(0.0f);
  leaning.trunkLean = 0.1f;  // both feet down: the line tilts by less than the lean
  auto both = bodyFrameFrom(test::posePerson(leaning));
  ASSERT_TRUE(both);
  const float tilt = std::acos(std::min(1.0f, float(both->rotation.row(1).dot(Vec3::UnitY()))));
  EXPECT_GT(tilt, 0.005f);
  EXPECT_LT(tilt, 0.5f * 0.1f + 0.005f);
}

// A correct performance by a smaller, slower person who leans 3 degrees forward throughout, with
// jitter on both recordings: SPEC §7.1's test. No limb may turn yellow (Z >= 0.6, where the
// colour map leaves green) at the end, nor live for more than 5 % of the graded frames (a few
// noisy frames may flash; a limb that stays yellow is a wrong message).
TEST(Grading, ANoisySlightlyLeaningCorrectPerformerSeesNoYellowLimb) {
  const auto expert = jittered(perform(armRaise, 150), 1);
  const auto user = jittered(perform(
                                 [](float t) {
                                   PoseAngles a = armRaise(t);
                                   a.trunkLean = 0.052f;  // 3 degrees
                                   return a;
                                 },
                                 170, 1.62f),
                             2);
  GradingOptions o;
  o.traceLive = true;
  auto r = gradeRecording(expert, user, o);
  ASSERT_TRUE(r) << r.error().message;
  for (std::size_t limb = 0; limb < kLimbCount; ++limb) {
    EXPECT_GE(r->limbScores[limb], 0.6f) << limbName(limb);
    std::size_t graded = 0, good = 0;
    for (const LimbScores& z : r->live) {
      if (std::isnan(z[limb])) continue;
      ++graded;
      good += z[limb] >= 0.6f ? 1 : 0;
    }
    EXPECT_EQ(graded, user.size()) << limbName(limb);
    EXPECT_GE(double(good), 0.95 * double(graded)) << limbName(limb);
  }
  // The paper's formulas on the same recordings do show yellow or red limbs (why the product
  // departs from them).
  o.method = GradingMethod::Paper;
  auto paper = gradeRecording(expert, user, o);
  ASSERT_TRUE(paper);
  EXPECT_LT(*std::ranges::min_element(paper->limbScores), 0.6f);
}

// A person who stands in the expert's first pose all session: the open end (eq. 5) calls that
// nearly perfect; the product's session cost, closed at the expert's end, makes them pay more
// than a correct performer.
TEST(Grading, APerformerWhoStandsStillPays) {
  const auto expert = jittered(perform(armRaise, 150), 3);
  const auto correct = jittered(perform(armRaise, 160, 1.62f), 4);
  auto still = jittered(perform([](float) { return armRaise(0.0f); }, 160, 1.62f), 5);
  auto good = gradeRecording(expert, correct);
  auto idle = gradeRecording(expert, still);
  ASSERT_TRUE(good && idle);
  EXPECT_GT(idle->sessionCost, 5.0f * good->sessionCost + 0.05f);
  EXPECT_LT(idle->openSessionCost, 0.5f * idle->sessionCost);
  EXPECT_LT(*std::ranges::min_element(idle->limbScores), 0.6f);
}

// The range-of-motion tolerance (grading.hpp): a person who raises the arms 10 % further than
// the expert (0.14 rad more at the top of an 80-degree raise) sees no yellow limb, while the same
// 0.14 rad on a limb the expert keeps still (the trunk leaning back throughout) is not
// tolerated: it costs that limb several times what the larger range costs the arms.
TEST(Grading, ALargerRangeOfMotionIsToleratedAndTheSameAngleOnAStillLimbIsNot) {
  const auto expert = jittered(perform(armRaise, 150), 6);
  const auto further = jittered(perform(
                                    [](float t) {
                                      PoseAngles a = armRaise(t);
                                      a.leftArmRaise = a.rightArmRaise =
                                          0.15f + 1.1f * (a.leftArmRaise - 0.15f);
                                      return a;
                                    },
                                    160, 1.66f),
                                7);
  const auto leaning = jittered(perform(
                                    [](float t) {
                                      PoseAngles a = armRaise(t);
                                      a.trunkLean = -0.14f;
                                      return a;
                                    },
                                    160, 1.66f),
                                8);
  GradingOptions o;  // up from gravity (+y here), as the kiosk's accelerometer gives it
  o.expertUp = o.userUp = Vec3::UnitY();
  auto a = gradeRecording(expert, further, o);
  auto b = gradeRecording(expert, leaning, o);
  ASSERT_TRUE(a && b);
  for (std::size_t limb = 0; limb < kLimbCount; ++limb)
    EXPECT_GE(a->limbScores[limb], 0.6f) << limbName(limb);
  constexpr std::size_t kUpperArmL = index(Joint::ElbowLeft), kSpine = index(Joint::ShoulderCenter);
  EXPECT_GT(b->jointCosts[kSpine], 3.0f * a->jointCosts[kUpperArmL] + 0.02f);
}

// Marching after a still second (the routine's start pose), the knees lifted to `lift` of the
// expert's height (hip and knee flexion scaled).
test::Motion marchingAfterAStill(float lift) {
  return [lift](float t) {
    constexpr float kStill = 0.15f;
    PoseAngles a = test::marching(t < kStill ? 0.0f : (t - kStill) / (1.0f - kStill));
    a.leftHip *= lift;
    a.rightHip *= lift;
    a.leftKnee *= lift;
    a.rightKnee *= lift;
    return a;
  };
}

// A marcher who lifts the knees to about a third of the expert's height (hip and knee flexion
// 0.57 of the expert's: 49 degrees instead of 86; grading.hpp, the cost over the movement). Each
// leg is lifted in about a third of the frames, and the session's mean over every frame dilutes
// the mistake (measured here: the worst leg limb at Z 0.33 from the whole path alone, yellow, as
// the virtual marchers of `eval grading` were); over the expert's movement it is red (0.06) and
// named, while a correct marcher of another stature and pace keeps every limb green (0.99).
TEST(Grading, AMarcherWhoHardlyLiftsTheKneesIsNamedAndRedOverTheMovement) {
  const auto expert = jittered(perform(marchingAfterAStill(1.0f), 240), 31);
  const auto low = jittered(perform(marchingAfterAStill(0.57f), 240, 1.7f), 32);
  const auto correct = jittered(perform(marchingAfterAStill(1.0f), 260, 1.62f), 33);
  GradingOptions o;
  o.expertUp = o.userUp = Vec3::UnitY();
  auto bad = gradeRecording(expert, low, o);
  auto good = gradeRecording(expert, correct, o);
  ASSERT_TRUE(bad && good);
  const std::size_t worst = worstLimb(bad->limbScores);
  const std::string name(limbName(worst));
  EXPECT_TRUE(name.ends_with("thigh") || name.ends_with("shin")) << name;
  EXPECT_LT(bad->limbScores[worst], 0.3f) << name;
  for (std::size_t limb = 0; limb < kLimbCount; ++limb)
    EXPECT_GE(good->limbScores[limb], 0.6f) << limbName(limb);

  // The same session over the whole path only (the bank's closed cost): yellow, not red.
  auto ex = routineFeatures(expert, GradingMethod::Product, o.expertUp);
  auto us = routineFeatures(low, GradingMethod::Product, o.userUp);
  ASSERT_TRUE(ex && us);
  Grader grader;
  ASSERT_TRUE(grader.configure(ex->features.size(), 0));
  ASSERT_TRUE(grader.setRoutine(ex->features, defaultSensitivity(), ex->weights, ex->noise));
  grader.setUserNoise(us->noise);
  Skeleton body;
  for (const Skeleton& s : low) {
    toBodyFrame(s, us->frame, body);
    grader.push(body);
  }
  JointCosts whole = grader.idtw().closedCosts();
  whole[index(Joint::HipRight)] = whole[index(Joint::HipLeft)];
  EXPECT_EQ(grader.closedJointCosts(), bad->jointCosts);
  EXPECT_GT(grader.limbScoresOf(whole)[worst], 0.3f) << name;
}

// A performer who leans back as the arms rise, from upright to 14 degrees at the top (the
// vertical press's mistake as the eval's forward-leaning people make it): the trunk is named worst
// and red with the product's sensitivity, which is strict on the body's axis (measured 0.24);
// with the paper's 10 above the hips the same lean ends at 0.63, which reads as nearly right.
TEST(Grading, ATrunkThatLeansBackAsTheArmsRiseIsNamedAndRed) {
  const auto expert = jittered(perform(armRaise, 150), 21);
  const auto leaning = jittered(perform(
                                    [](float t) {
                                      PoseAngles a = armRaise(t);
                                      a.trunkLean = -0.25f * std::sin(float(M_PI) * t);
                                      return a;
                                    },
                                    160, 1.7f),
                                22);
  GradingOptions o;
  o.expertUp = o.userUp = Vec3::UnitY();
  auto product = gradeRecording(expert, leaning, o);
  o.nu = paperSensitivity();
  auto paperNu = gradeRecording(expert, leaning, o);
  ASSERT_TRUE(product && paperNu);
  const std::size_t worst = worstLimb(product->limbScores);
  const std::size_t upperSpine = index(Joint::ShoulderCenter) - 1, neck = index(Joint::Head) - 1;
  EXPECT_TRUE(worst == upperSpine || worst == neck) << limbName(worst);
  EXPECT_LT(product->limbScores[worst], 0.3f);
  EXPECT_GT(paperNu->limbScores[worst], 0.3f);
}

// The ranking cost of a session (closedJointCosts(ranking)) per joint of the body's axis, and the
// same joints' closed costs that colour the limbs.
struct AxisCosts {
  JointCosts closed{}, ranking{};
};
AxisCosts axisCosts(const std::vector<Skeleton>& expert, const std::vector<Skeleton>& user) {
  auto ex = routineFeatures(expert, GradingMethod::Product, Vec3::UnitY());
  auto us = routineFeatures(user, GradingMethod::Product, Vec3::UnitY());
  EXPECT_TRUE(ex && us);
  Grader g;
  EXPECT_TRUE(g.configure(ex->features.size(), 0, GradingMethod::Product, user.size()));
  EXPECT_TRUE(g.setRoutine(ex->features, defaultSensitivity(), ex->weights, ex->noise));
  g.setUserNoise(us->noise);
  Skeleton body;
  for (const Skeleton& s : user) {
    toBodyFrame(s, us->frame, body);
    g.push(body);
  }
  AxisCosts out;
  out.closed = g.closedJointCosts(&out.ranking);
  return out;
}

// Compensation: a trunk that sways as the arms rise costs the ranking beyond the share of its
// closed cost that a still limb counts (kAxisSwayWeight), while a trunk held leaning by the same
// angle from the start (the person's own stance) costs only that share.
TEST(Grading, ATrunkThatSwaysDuringTheExerciseCostsTheRankingMoreThanOneHeldLeaning) {
  const auto expert = jittered(perform(armRaise, 150), 31);
  const auto swaying = jittered(perform(
                                    [](float t) {
                                      PoseAngles a = armRaise(t);
                                      a.trunkLean = 0.25f * std::sin(float(M_PI) * t);
                                      return a;
                                    },
                                    150),
                                32);
  const auto held = jittered(perform(
                                 [](float t) {
                                   PoseAngles a = armRaise(t);
                                   a.trunkLean = 0.25f;
                                   return a;
                                 },
                                 150),
                             33);
  const AxisCosts sway = axisCosts(expert, swaying), lean = axisCosts(expert, held);
  for (std::size_t i : kAxisFeatures) {
    // The median chord of a lean 0.25 sin(pi t): about 0.18 beyond the expert's.
    EXPECT_GT(sway.ranking[i] - kStillLimbRankWeight * sway.closed[i],
              0.5f * kAxisSwayWeight * 0.18f)
        << jointName(i);
    EXPECT_NEAR(lean.ranking[i], kStillLimbRankWeight * lean.closed[i], 0.01f) << jointName(i);
  }
}

TEST(Grading, LimbsAreGreyUntilGraded) {
  auto features = recordingFeatures(perform(armRaise, 60));
  ASSERT_TRUE(features);
  Grader g;
  ASSERT_TRUE(g.configure(60, 0));
  ASSERT_TRUE(g.setRoutine(*features, defaultSensitivity()));
  for (std::size_t limb = 0; limb < kLimbCount; ++limb) EXPECT_FALSE(g.graded(limb));
  EXPECT_TRUE(std::isnan(g.liveScores()[0]));
  // A first frame whose left arm is not tracked: that arm stays grey, the rest is graded.
  auto frames = perform(armRaise, 2, 1.7f);
  Skeleton s;
  toBodyFrame(frames[0], *bodyFrameOfRecording(frames), s);
  for (Joint j : {Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft}) {
    s.state[index(j)] = TrackingState::NotTracked;
  }
  g.push(s);
  EXPECT_FALSE(g.graded(index(Joint::ElbowLeft) - 1));
  EXPECT_FALSE(g.graded(index(Joint::HandLeft) - 1));
  EXPECT_TRUE(g.graded(index(Joint::ElbowRight) - 1));
  EXPECT_TRUE(g.graded(index(Joint::HipRight) - 1));  // the pelvis
  EXPECT_FALSE(std::isnan(g.liveScores()[index(Joint::Head) - 1]));
}

// The live match in a hold (grading.hpp, kLiveLookaheadFrames): the expert sinks, holds and
// rises, and during the hold its left arm rises by 9 degrees for a while. A slower user keeps the
// arm where the expert first held it: over the hold the shared path stays at the hold's first
// frames (the arm matches there), so when the user rises, the best match still shows the expert
// sunk. The legs are the expert's throughout, so they must stay good live: the best match alone
// gives the shins 87-89 % of frames good. A user whose right leg does not bend still sees it red
// for most of the session after the sink.
PoseAngles sinkHoldRise(float t, bool armSettles, float rightDepth) {
  PoseAngles a;
  const float s = t < 0.15f ? t / 0.15f : t < 0.7f ? 1.0f : t < 0.85f ? (0.85f - t) / 0.15f : 0.0f;
  a.leftHip = 0.6f * s;
  a.leftKnee = 1.1f * s;
  a.rightHip = 0.6f * rightDepth * s;
  a.rightKnee = 1.1f * rightDepth * s;
  if (armSettles && t > 0.3f && t < 0.6f) a.leftArmRaise = 0.31f;
  return a;
}

TEST(Grading, LiveColoursFollowAUserWhoLeavesAHoldTheSharedPathLagsIn) {
  const auto expert =
      jittered(perform([](float t) { return sinkHoldRise(t, true, 1.0f); }, 240), 11);
  const auto correct =
      jittered(perform([](float t) { return sinkHoldRise(t, false, 1.0f); }, 300, 1.68f), 12);
  const auto stiff =
      jittered(perform([](float t) { return sinkHoldRise(t, false, 0.0f); }, 300, 1.68f), 13);
  GradingOptions o;
  o.traceLive = true;
  o.expertUp = o.userUp = Vec3::UnitY();
  auto good = gradeRecording(expert, correct, o);
  auto bad = gradeRecording(expert, stiff, o);
  ASSERT_TRUE(good && bad);
  // A limb's live share of frames at >= 0.6 among the frames from `from` on.
  auto goodShare = [](const GradeResult& r, std::size_t limb, std::size_t from) {
    std::size_t graded = 0, ok = 0;
    for (std::size_t k = from; k < r.live.size(); ++k) {
      if (std::isnan(r.live[k][limb])) continue;
      ++graded;
      ok += r.live[k][limb] >= 0.6f ? 1 : 0;
    }
    return graded ? double(ok) / double(graded) : 0.0;
  };
  for (Joint j : {Joint::KneeLeft, Joint::AnkleLeft, Joint::KneeRight, Joint::AnkleRight}) {
    const std::size_t limb = index(j) - 1;
    EXPECT_GE(goodShare(*good, limb, 0), 0.95) << limbName(limb);
  }
  for (Joint j : {Joint::KneeRight, Joint::AnkleRight}) {
    const std::size_t limb = index(j) - 1;
    EXPECT_LT(goodShare(*bad, limb, 60), 0.5) << limbName(limb);
  }
}

}  // namespace
}  // namespace tandem
