// Repetitions and range of motion (core/repetitions.hpp) on the virtual person's true joints:
// whole cycles are counted, a half repetition and a cut last cycle are not, a first one already
// under way when the recording starts is, a pause changes nothing, the ranges match the truth,
// smoothing keeps a repetition's turning points, a held pose's jitter repeats nothing, a moment
// away is no repetition, a side as far along both is the one expected next, and counting
// allocates nothing per frame.

#include "core/repetitions.hpp"

#include <numbers>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "core/own_repetitions.hpp"
#include "core/voting.hpp"
#include "virtual_kinect/repetition_truth.hpp"

namespace tandem::virt {
namespace {

constexpr double kPeriod = 1.0 / 30.0;

// The true skeleton at each frame, the person's pose optionally replaced (half a cycle, a pause).
struct Take {
  std::vector<Skeleton> frames;
  std::vector<std::int64_t> times;
};

template <class PoseAt>
Take record(const Performance& p, double seconds, PoseAt poseAt) {
  Take t;
  const Vec3 origin = p.jointsAt(0)[index(Joint::HipCenter)];
  for (double s = 0; s < seconds; s += kPeriod) {
    t.frames.push_back(trueBodySkeleton(poseJoints(poseAt(s), p.dimensions()), origin));
    t.times.push_back(std::llround(s * 1e6));
  }
  return t;
}

Take whole(const Performance& p, double cycles) {
  const double end = cycles * p.clipCycleSeconds();
  double seconds = 0;
  while (p.performanceSeconds(seconds) < end) seconds += kPeriod;
  return record(p, seconds + 0.5, [&](double s) { return p.poseAt(s); });
}

RepetitionModel expertOf(Exercise e) {
  PersonVariation v = PersonVariation::fromSeed(1);
  v.shape.stature = 1.80f;
  const Performance expert(exerciseClip(e, false), v);
  auto m = expertRepetitions(whole(expert, 2).frames);
  EXPECT_TRUE(m.has_value());
  return m ? *m : RepetitionModel{};
}

TEST(Repetitions, TheExpertsTwoCyclesAreTwoRepetitionsOfEveryExercise) {
  for (Exercise e : kExercises) {
    const RepetitionModel m = expertOf(e);
    EXPECT_EQ(m.repetitions(), 2u) << exerciseName(e);
    // Marching's left and right lifts, and the forms' two mirrored sides, are one repetition.
    const bool twoSided = e == Exercise::Marching || e == Exercise::BrushKnee ||
                          e == Exercise::HorseMane;
    EXPECT_EQ(m.phases, twoSided ? 2u : 1u) << exerciseName(e);
  }
}

// The body tracker's first frame from depth can be far from the person's pose (the horse stance
// expert's at depth lay 1.4 from the start pose, most of the way to the hold): it is one of the
// start pose's frames, which the counter does not read, and the expert's excursions are read as
// the counter reads them. It made an excursion of its own, the three did not repeat, and the
// recording was one repetition.
TEST(Repetitions, AWildFirstFrameIsNotAnExcursionOfTheExperts) {
  for (Exercise e : kExercises) {
    PersonVariation v = PersonVariation::fromSeed(1);
    v.shape.stature = 1.80f;
    const Performance expert(exerciseClip(e, false), v);
    Take take = whole(expert, 2);
    take.frames[0] = take.frames[take.frames.size() / 4];  // a pose from the first repetition
    take.frames[0].timestampUs = 0;
    auto m = expertRepetitions(take.frames);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->repetitions(), 2u) << exerciseName(e);
  }
}

// A raised knee the tracker flips front to back for a few frames (the thigh behind the body, as
// no hip extends): the expert's hip range stays what the leg did, not 150 degrees.
TEST(Repetitions, ALegFlippedBehindTheBodyIsNotARangeOfMotion) {
  PersonVariation v = PersonVariation::fromSeed(1);
  v.shape.stature = 1.80f;
  const Performance expert(exerciseClip(Exercise::Marching, false), v);
  const Take clean = whole(expert, 2);
  Take flipped = clean;
  const auto hipRight = static_cast<std::size_t>(MotionAngle::HipFlexionRight);
  std::size_t glitched = 0;
  for (std::size_t k = 0; k + 1 < flipped.frames.size() && glitched < 8; ++k) {
    Skeleton& s = flipped.frames[k];
    const Vec3 hip = s[index(Joint::HipRight)];
    if ((s[index(Joint::KneeRight)] - hip).z() > -0.25f) continue;  // the knee well up in front
    for (Joint j : {Joint::KneeRight, Joint::AnkleRight, Joint::FootRight})
      s[index(j)].z() = 2 * hip.z() - s[index(j)].z();  // mirrored behind the hip
    ++glitched;
  }
  ASSERT_EQ(glitched, 8u);
  auto ref = expertRepetitions(clean.frames);
  auto m = expertRepetitions(flipped.frames);
  ASSERT_TRUE(ref && m);
  EXPECT_LT(ref->target[hipRight], 110.0f);
  EXPECT_NEAR(m->target[hipRight], ref->target[hipRight], 5.0f);
}

TEST(Repetitions, EveryWholeCycleIsCountedAndItsRangeIsTheTruths) {
  for (Exercise e : kExercises) {
    const RepetitionModel model = expertOf(e);
    for (bool mistake : {false, true}) {
      const Performance user(exerciseClip(e, mistake), PersonVariation::fromSeed(4));
      const Take take = whole(user, 3);
      const RepetitionTruth truth = repetitionTruth(user, take.times);
      ASSERT_EQ(truth.repetitions.size(), 3u);
      auto counted = countRepetitions(model, take.frames);
      ASSERT_TRUE(counted.has_value());
      EXPECT_EQ(counted->count, 3u) << exerciseName(e) << (mistake ? " mistaken" : "");
      if (counted->count != 3u) continue;
      for (std::size_t r = 0; r < 3; ++r) {
        for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
          if (!model.worked[a]) continue;
          EXPECT_NEAR(counted->repetitions[r].range[a], truth.repetitions[r].range[a], 2.0)
              << exerciseName(e) << " " << motionAngleName(a) << " repetition " << r;
        }
      }
    }
  }
}

TEST(Repetitions, AHalfRepetitionIsNotCounted) {
  const RepetitionModel model = expertOf(Exercise::BarCurl);
  const Performance user(exerciseClip(Exercise::BarCurl, false), PersonVariation::fromSeed(4));
  const PoseParams start = user.poseAt(0);
  const double cycle = user.clipCycleSeconds();
  double end = 0;
  while (user.performanceSeconds(end) < 3 * cycle) end += kPeriod;
  // The second of three curls goes half way up and back.
  const Take take = record(user, end + 0.5, [&](double s) {
    const double tau = user.performanceSeconds(s);
    const PoseParams p = user.poseAt(s);
    return tau >= cycle && tau < 2 * cycle ? scaledAbout(p, start, 0.5f) : p;
  });
  auto counted = countRepetitions(model, take.frames);
  ASSERT_TRUE(counted.has_value());
  EXPECT_EQ(counted->count, 2u);
}

TEST(Repetitions, ACycleCutShortIsNotCounted) {
  const RepetitionModel model = expertOf(Exercise::BarCurl);
  const Performance user(exerciseClip(Exercise::BarCurl, false), PersonVariation::fromSeed(4));
  // Two whole curls, then the recording stops at the top of the third.
  double end = 0;
  while (user.performanceSeconds(end) < 2.6 * user.clipCycleSeconds()) end += kPeriod;
  const Take take = record(user, end, [&](double s) { return user.poseAt(s); });
  EXPECT_EQ(repetitionTruth(user, take.times).repetitions.size(), 2u);
  auto counted = countRepetitions(model, take.frames);
  ASSERT_TRUE(counted.has_value());
  EXPECT_EQ(counted->count, 2u);
}

TEST(Repetitions, APauseAtTheTopChangesNothing) {
  const RepetitionModel model = expertOf(Exercise::VerticalPress);
  const Performance user(exerciseClip(Exercise::VerticalPress, false),
                         PersonVariation::fromSeed(5));
  const double cycle = user.clipCycleSeconds();
  double end = 0;
  while (user.performanceSeconds(end) < 2 * cycle) end += kPeriod;
  // Three seconds held at the top of the first press (performance time frozen there).
  double top = 0;
  while (user.performanceSeconds(top) < 0.6 * cycle) top += kPeriod;
  const Take take = record(user, end + 3.5, [&](double s) {
    return user.poseAt(s < top ? s : s < top + 3.0 ? top : s - 3.0);
  });
  auto counted = countRepetitions(model, take.frames);
  ASSERT_TRUE(counted.has_value());
  EXPECT_EQ(counted->count, 2u);
}

// A person who lowers the bar less far after each curl (a quarter of the way up after the
// first, near half way after the second) and curls from there: each curl rises from where they
// rest and comes back there, so each is a repetition, though the second rest is further from
// the start pose than kBackShare of the reach (counted by the expert's excursions alone, so that
// the person's own motion does not decide it).
TEST(Repetitions, ARepetitionReturnsToWhereThePersonRestsNotToTheStart) {
  const RepetitionModel model = expertOf(Exercise::BarCurl);
  const Performance user(exerciseClip(Exercise::BarCurl, false), PersonVariation::fromSeed(4));
  const double cycle = user.clipCycleSeconds();
  double end = 0, top = 0;
  while (user.performanceSeconds(end) < 3 * cycle) end += kPeriod;
  while (user.performanceSeconds(top) < 0.5 * cycle) top += kPeriod;
  const PoseParams atTop = user.poseAt(top);
  // Scaled about the top, each curl from one top to the next: the pose is continuous there.
  const Take take = record(user, end + 0.5, [&](double s) {
    const double tau = user.performanceSeconds(s) / cycle;
    const float towardsStart = tau < 0.5 ? 1.0f : tau < 1.5 ? 0.75f : tau < 2.5 ? 0.55f : 1.0f;
    return scaledAbout(user.poseAt(s), atTop, towardsStart);
  });
  RepetitionCounter counter;
  counter.configure(model, 16, 0);
  for (const Skeleton& s : take.frames) counter.push(s);
  counter.finish();
  EXPECT_EQ(counter.count(), 3u);
}

TEST(Repetitions, ARecordingThatStartsPartwayCountsThatRepetition) {
  // As a take cut from a longer one: the first curl already under way (its start pose is
  // partway up), then two whole curls.
  const RepetitionModel model = expertOf(Exercise::BarCurl);
  const Performance user(exerciseClip(Exercise::BarCurl, false), PersonVariation::fromSeed(4));
  const double cycle = user.clipCycleSeconds();
  double end = 0;
  while (user.performanceSeconds(end) < 3 * cycle) end += kPeriod;
  for (double partway : {0.25, 0.4, 0.5}) {
    double begin = 0;
    while (user.performanceSeconds(begin) < partway * cycle) begin += kPeriod;
    const Take take =
        record(user, end + 0.5 - begin, [&](double s) { return user.poseAt(s + begin); });
    auto counted = countRepetitions(model, take.frames);
    ASSERT_TRUE(counted.has_value());
    EXPECT_EQ(counted->count, 3u) << "from " << partway << " of the first cycle";
  }
}

TEST(Repetitions, AnAngleFromAJointTheSensorDidNotSeeIsUndefined) {
  // A standing person with the left elbow bent 90 degrees, then the same with the left wrist
  // Inferred (the sensor's guess, often folded against the upper arm): that frame's left elbow
  // flexion is no angle at all, not the guess's extreme; the right arm's stays.
  Skeleton s;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    s.position[j] = Vec3::Zero();
    s.state[j] = TrackingState::Tracked;
  }
  s.position[index(Joint::ShoulderLeft)] = Vec3(-0.2f, 1.4f, 0.0f);
  s.position[index(Joint::ElbowLeft)] = Vec3(-0.2f, 1.1f, 0.0f);
  s.position[index(Joint::WristLeft)] = Vec3(-0.2f, 1.1f, -0.25f);
  s.position[index(Joint::ShoulderRight)] = Vec3(0.2f, 1.4f, 0.0f);
  s.position[index(Joint::ElbowRight)] = Vec3(0.2f, 1.1f, 0.0f);
  s.position[index(Joint::WristRight)] = Vec3(0.2f, 0.85f, 0.0f);
  const auto left = static_cast<std::size_t>(MotionAngle::ElbowFlexionLeft);
  const auto right = static_cast<std::size_t>(MotionAngle::ElbowFlexionRight);
  EXPECT_NEAR(motionAngles(s)[left], 90.0f, 0.1f);
  s.state[index(Joint::WristLeft)] = TrackingState::Inferred;
  EXPECT_TRUE(std::isnan(motionAngles(s)[left]));
  EXPECT_NEAR(motionAngles(s)[right], 0.0f, 0.1f);
  s.state[index(Joint::ElbowLeft)] = TrackingState::NotTracked;
  EXPECT_TRUE(std::isnan(motionAngles(s)[static_cast<std::size_t>(MotionAngle::ShoulderFlexionLeft)]));
}

TEST(Repetitions, AnArmRaisedForwardOutOfTheFrontalPlaneHasNoAbduction) {
  // The left upper arm raised 60 degrees from straight down, turned from the side towards the
  // front: 45 degrees forward, 0.79 of it lies in the frontal plane and its abduction is an
  // angle; 75 degrees forward (a horse mane's arm), 0.55, under kPlaneShare: none, where the
  // old share (0.5) still gave one, whose error grows as 1 / cos of the arm's turn out of it.
  const auto abduction = static_cast<std::size_t>(MotionAngle::ShoulderAbductionLeft);
  auto raised = [](double forwardDeg) {
    Skeleton s;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      s.position[j] = Vec3::Zero();
      s.state[j] = TrackingState::Tracked;
    }
    const double lift = 60.0 * std::numbers::pi / 180.0, turn = forwardDeg * std::numbers::pi / 180.0;
    const Vec3 arm(-float(std::sin(lift) * std::cos(turn)), -float(std::cos(lift)),
                   -float(std::sin(lift) * std::sin(turn)));
    s.position[index(Joint::ShoulderLeft)] = Vec3(-0.2f, 1.4f, 0.0f);
    s.position[index(Joint::ElbowLeft)] = s.position[index(Joint::ShoulderLeft)] + 0.3f * arm;
    s.position[index(Joint::WristLeft)] = s.position[index(Joint::ElbowLeft)] + 0.25f * arm;
    return motionAngles(s);
  };
  EXPECT_NEAR(raised(0)[abduction], 60.0f, 0.1f);
  EXPECT_FALSE(std::isnan(raised(45)[abduction]));
  EXPECT_TRUE(std::isnan(raised(75)[abduction]));
}

TEST(Repetitions, AnArmRaisedPastOverheadHasARangeNotAFullTurn) {
  // The right upper arm swept forward from straight down, through overhead, to 10 degrees past
  // it (a press's top): its flexion runs 0 -> 190 degrees and the sweep's range is 190, where
  // the angle that jumped from +180 to -180 at the top gave a range of nearly 360.
  const auto flexion = static_cast<std::size_t>(MotionAngle::ShoulderFlexionRight);
  AngleExtent extent;
  float top = 0;
  for (int deg = 0; deg <= 190; deg += 5) {
    Skeleton s;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      s.position[j] = Vec3::Zero();
      s.state[j] = TrackingState::Tracked;
    }
    const double r = deg * std::numbers::pi / 180.0;
    // The body frame faces -z: forward is -z, up is +y.
    const Vec3 arm(0.0f, -float(std::cos(r)), -float(std::sin(r)));
    s.position[index(Joint::ShoulderRight)] = Vec3(0.2f, 1.4f, 0.0f);
    s.position[index(Joint::ElbowRight)] = s.position[index(Joint::ShoulderRight)] + 0.3f * arm;
    s.position[index(Joint::WristRight)] = s.position[index(Joint::ElbowRight)] + 0.25f * arm;
    const MotionAngles a = motionAngles(s);
    top = a[flexion];
    extent.add(a);
  }
  EXPECT_NEAR(top, 190.0f, 0.1f);
  EXPECT_NEAR(extent.ranges()[flexion], 190.0f, 0.1f);
  // The other way stays negative: the right upper arm across the chest (inwards is -x), 9.5
  // degrees above level, is adducted 99.5 degrees, not abducted 260.5.
  Skeleton across;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    across.position[j] = Vec3::Zero();
    across.state[j] = TrackingState::Tracked;
  }
  across.position[index(Joint::ShoulderRight)] = Vec3(0.2f, 1.4f, 0.0f);
  across.position[index(Joint::ElbowRight)] = Vec3(-0.1f, 1.45f, 0.0f);
  across.position[index(Joint::WristRight)] = Vec3(-0.35f, 1.45f, 0.0f);
  EXPECT_NEAR(motionAngles(across)[static_cast<std::size_t>(MotionAngle::ShoulderAbductionRight)],
              -99.46f, 0.1f);
}

TEST(Repetitions, AHipTheVotePulledOffThePelvisKeepsTheThighsFlexion) {
  // A marcher's right thigh lifted level towards both sensors, the knee bent 90 degrees. One
  // sensor sees it all; the other reports the right hip Tracked on the lifted thigh in front of
  // it, 2.5 cm behind the knee's surface. The vote (eq. 1's distance leaves the thigh out: it is
  // the hip's own limb) follows that report, so the fused hip turns forward about HipCenter and
  // the thigh and shin hung from it tilt: the hip read 84 and the knee 96 degrees. Put back on
  // the pelvis, the fused right leg reads 90 and 90.
  Skeleton truth;
  auto put = [&](Joint j, float x, float y, float z) {
    truth.position[index(j)] = Vec3(x, y, z);
    truth.state[index(j)] = TrackingState::Tracked;
  };
  put(Joint::HipCenter, 0, 1.0f, 0);
  put(Joint::Spine, 0, 1.2f, 0);
  put(Joint::ShoulderCenter, 0, 1.5f, 0);
  put(Joint::Head, 0, 1.7f, 0);
  for (float side : {-1.0f, 1.0f}) {
    const bool left = side < 0;
    put(left ? Joint::ShoulderLeft : Joint::ShoulderRight, side * 0.18f, 1.45f, 0);
    put(left ? Joint::ElbowLeft : Joint::ElbowRight, side * 0.2f, 1.17f, 0);
    put(left ? Joint::WristLeft : Joint::WristRight, side * 0.2f, 0.92f, 0);
    put(left ? Joint::HandLeft : Joint::HandRight, side * 0.2f, 0.84f, 0);
    put(left ? Joint::HipLeft : Joint::HipRight, side * 0.09f, 0.945f, 0);
  }
  put(Joint::KneeLeft, -0.09f, 0.5f, 0);
  put(Joint::AnkleLeft, -0.09f, 0.07f, 0);
  put(Joint::FootLeft, -0.09f, 0.02f, -0.08f);
  put(Joint::KneeRight, 0.09f, 0.945f, -0.45f);  // the thigh level, forward (-z)
  put(Joint::AnkleRight, 0.09f, 0.515f, -0.45f);  // the shin straight down
  put(Joint::FootRight, 0.09f, 0.465f, -0.53f);
  LimbLengths lengths{};
  for (std::size_t j = 1; j < kJointCount; ++j)
    lengths[j] = (truth[j] - truth[static_cast<std::size_t>(parentOf(j))]).norm();
  std::array<Skeleton, 2> seen = {truth, truth};
  seen[1].position[index(Joint::HipRight)] = Vec3(0.09f, 0.93f, -0.425f);
  VotingSolver voting;
  voting.configure(2, lengths);
  const Skeleton fused = voting.vote(seen);
  ASSERT_GT((fused[index(Joint::HipRight)] - truth[index(Joint::HipRight)]).norm(), 0.05f)
      << "the vote follows the hip reported on the thigh";
  const MotionAngles a = motionAngles(fused);
  EXPECT_NEAR(a[static_cast<std::size_t>(MotionAngle::HipFlexionRight)], 90.0f, 1.0f);
  EXPECT_NEAR(a[static_cast<std::size_t>(MotionAngle::KneeFlexionRight)], 90.0f, 1.0f);
  // The girdle the truth holds is left as it is, and so are the limbs of the other side.
  const MotionAngles t = motionAngles(truth);
  EXPECT_NEAR(t[static_cast<std::size_t>(MotionAngle::HipFlexionRight)], 90.0f, 0.1f);
  EXPECT_NEAR(a[static_cast<std::size_t>(MotionAngle::KneeFlexionLeft)],
              t[static_cast<std::size_t>(MotionAngle::KneeFlexionLeft)], 0.1f);
}

TEST(Repetitions, SmoothingKeepsARepetitionsTurningPoints) {
  // A curl's elbow, 90 degrees over a 3 s cycle, from straight to flexed and back: the median
  // and the mean after it leave its range within a degree and a half.
  AngleSmoother smoother;
  AngleExtent extent;
  for (int t = 0; t <= 90; ++t) {
    MotionAngles a;
    a.fill(std::nanf(""));
    a[0] = float(45.0 - 45.0 * std::cos(2.0 * 3.14159265358979 * t / 90.0));
    extent.add(smoother.push(a));
  }
  EXPECT_NEAR(extent.ranges()[0], 90.0f, 1.5f);
  EXPECT_EQ(extent.ranges()[1], 0.0f);  // never defined
}

TEST(Repetitions, AJointSeenInOneFrameOfFiveDoesNotSetTheRange) {
  // A curl's elbow held at 135 degrees at the top, where the sensor sees the elbow every other
  // frame, then one frame in five, and in three of those glimpses places it at 175, further from
  // the angle held than kGlimpseJumpDeg: the range is the held top's, not the glimpses'.
  AngleSmoother smoother;
  AngleExtent extent;
  for (int t = 0; t <= 90; ++t) {
    MotionAngles a;
    a.fill(std::nanf(""));
    a[0] = float(67.5 - 67.5 * std::cos(2.0 * 3.14159265358979 * std::min(t, 45) / 90.0));
    if (t >= 45 && t < 55 && t % 2) a[0] = std::nanf("");  // the top, seen every other frame
    if (t >= 55 && t % 5 != 0) a[0] = std::nanf("");       // then one frame in five ...
    if (t >= 60 && t % 5 == 0 && t <= 70) a[0] = 175.0f;   // ... twice placed far off
    extent.add(smoother.push(a));
  }
  EXPECT_NEAR(extent.ranges()[0], 135.0f, 1.5f);
}

TEST(Repetitions, ABurstOfAJointSeenAmidFramesItIsNotDoesNotSetTheRange) {
  // An arm hanging (abduction 0) that the sensor stops seeing, then sees in three of five frames
  // placed raised across the head (-117 degrees), then loses again: no range.
  AngleSmoother smoother;
  AngleExtent extent;
  constexpr std::size_t kAbduction = static_cast<std::size_t>(MotionAngle::ShoulderAbductionRight);
  for (int t = 0; t < 60; ++t) {
    MotionAngles a;
    a.fill(std::nanf(""));
    if (t < 20) a[kAbduction] = 0.0f;
    if (t == 40 || t == 41 || t == 44) a[kAbduction] = -117.0f;
    extent.add(smoother.push(a));
  }
  EXPECT_NEAR(extent.ranges()[kAbduction], 0.0f, 0.1f);
}

// One limb (the left forearm's direction) swung from down towards the front and back over 30
// frames, with 10 frames of rest either side, once per amplitude (degrees).
std::vector<JointDirections> swings(std::initializer_list<double> amplitudes) {
  std::vector<JointDirections> out;
  for (double a : amplitudes)
    for (int t = 0; t < 50; ++t) {
      const double phase = t < 10 || t >= 40 ? 0.0 : (t - 10) / 30.0;
      const double angle = a * std::numbers::pi / 180.0 * 0.5 * (1 - std::cos(2 * std::numbers::pi * phase));
      JointDirections pose = zeroJoints();
      pose[index(Joint::WristLeft)] = Vec3(0.0f, -float(std::cos(angle)), -float(std::sin(angle)));
      pose[index(Joint::ShoulderLeft)] = Vec3(-1.0f, 0.0f, 0.0f);
      out.push_back(pose);
    }
  return out;
}

OwnRepeats ownRepeats(const std::vector<JointDirections>& poses) {
  OwnMotion own;
  own.configure(poses.size());
  for (const JointDirections& p : poses) own.push(p);
  return own.repeats();
}

TEST(Repetitions, APersonsOwnMotionRepeatsOncePerRepetition) {
  const OwnRepeats four = ownRepeats(swings({90, 90, 90, 90}));
  EXPECT_NEAR(double(four.period), 50.0, 1.0);
  EXPECT_EQ(four.count, 4u);
  EXPECT_EQ(four.spanned, 4u);
  // A half swing is the same motion, not as far: not a repetition.
  const OwnRepeats withHalf = ownRepeats(swings({90, 90, 40, 90, 90}));
  EXPECT_EQ(withHalf.count, 4u);
  EXPECT_EQ(withHalf.spanned, 4u);
  // One swing does not repeat: no period, no count of its own.
  const OwnRepeats one = ownRepeats(swings({90}));
  EXPECT_EQ(one.period, 0u);
  EXPECT_EQ(one.count, 0u);
}

// Both thighs lowered 40 degrees and held for ten seconds, once, with a tracker's jitter (about
// 2 degrees a frame, smoothed over a few frames) throughout: the jitter through the hold
// repeats nothing.
std::vector<JointDirections> heldStance() {
  std::mt19937 random(7);
  const auto jitter = [&random] { return (double(random()) / double(std::mt19937::max()) - 0.5) * 0.12; };
  std::vector<JointDirections> out;
  Vec3 drift[2] = {Vec3::Zero(), Vec3::Zero()};
  for (int t = 0; t < 420; ++t) {
    const double lowered = t < 30 ? 0.0 : t < 60 ? (t - 30) / 30.0 : t < 360 ? 1.0 : t < 390 ? (390 - t) / 30.0 : 0.0;
    const double angle = 40.0 * std::numbers::pi / 180.0 * lowered;
    JointDirections pose = zeroJoints();
    const Joint knees[2] = {Joint::KneeLeft, Joint::KneeRight};
    for (int side = 0; side < 2; ++side) {
      drift[side] = 0.6f * drift[side] + Vec3(float(jitter()), float(jitter()), float(jitter()));
      const float outwards = side == 0 ? -1.0f : 1.0f;
      const Vec3 thigh(outwards * float(std::sin(angle)), -float(std::cos(angle)), 0.0f);
      pose[index(knees[side])] = (thigh + drift[side]).normalized();
    }
    out.push_back(pose);
  }
  return out;
}

TEST(Repetitions, AHeldPoseRepeatsNoneOfItsJitter) {
  const OwnRepeats held = ownRepeats(heldStance());
  EXPECT_EQ(held.count, 0u);
  EXPECT_EQ(held.spanned, 0u);
  EXPECT_EQ(held.period, 0u);
}

// A horse stance of two repetitions whose forearms, as the body tracker's from depth, swing 15
// degrees either way once a second throughout: the person's own motion then repeats once a
// second, and the count was 24 (the depth horse stance's own periods were 31-47 frames, and its
// counts 16-40 for 2-4); a repetition of the exercise is not a tenth of the expert's, and no
// period is now shorter than kOwnPeriodShare of it.
TEST(Repetitions, ASwingMuchFasterThanTheExpertsRepetitionIsNotOne) {
  const RepetitionModel model = expertOf(Exercise::HorseStance);
  const Performance user(exerciseClip(Exercise::HorseStance, false), PersonVariation::fromSeed(4));
  Take take = whole(user, 2);
  ASSERT_EQ(repetitionTruth(user, take.times).repetitions.size(), 2u);
  for (std::size_t t = 0; t < take.frames.size(); ++t) {
    const float swing = 15.0f * std::numbers::pi_v<float> / 180.0f *
                        float(std::sin(2 * std::numbers::pi * double(t) / 30.0));
    const Eigen::AngleAxisf turn(swing, Vec3::UnitX());
    Skeleton& s = take.frames[t];
    for (auto [elbow, wrist, hand] : {std::array{Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft},
                                      std::array{Joint::ElbowRight, Joint::WristRight, Joint::HandRight}}) {
      const Vec3 at = s[index(elbow)];
      s[index(wrist)] = at + turn * Vec3(s[index(wrist)] - at);
      s[index(hand)] = at + turn * Vec3(s[index(hand)] - at);
    }
  }
  auto counted = countRepetitions(model, take.frames);
  ASSERT_TRUE(counted.has_value());
  EXPECT_GE(counted->own.period, model.shortestOwnPeriod());
  EXPECT_EQ(counted->count, 2u);
}

// Two whole correct cycles of a person other than the expert, and their truth.
struct TakeAndTruth {
  Take take;
  RepetitionTruth truth;
};
TakeAndTruth twoCorrectRepetitions(Exercise e) {
  const Performance user(exerciseClip(e, false), PersonVariation::fromSeed(4));
  Take take = whole(user, 2);
  RepetitionTruth truth = repetitionTruth(user, take.times);
  return {std::move(take), std::move(truth)};
}

// A horse stance of two repetitions whose legs flick to the sunk pose for a third of a second
// before the first, as the body tracker's from depth went out and back with a foot lifted to
// step aside (the narrow mistaken stance counted 7 for 4): an excursion back that soon, under
// kBriefExcursionShare of the expert's, is no repetition. Before, it was counted: 3.
TEST(Repetitions, AMomentAwayIsNotARepetition) {
  const RepetitionModel model = expertOf(Exercise::HorseStance);
  ASSERT_GT(model.excursionFrames, 0u);
  auto [take, truth] = twoCorrectRepetitions(Exercise::HorseStance);
  ASSERT_EQ(truth.repetitions.size(), 2u);
  const std::size_t flick = 10;  // frames: a third of a second
  ASSERT_LT(double(flick), kBriefExcursionShare * double(model.excursionFrames));
  // A second and a half standing first, the sunk pose (from the middle of the first
  // repetition) held for the flick in it.
  const RepetitionRange& first = truth.repetitions.front();
  const Skeleton sunk = take.frames[(first.first + first.last) / 2];
  const std::size_t rest = 45;
  take.frames.insert(take.frames.begin(), rest, take.frames.front());
  for (std::size_t t = kRepStartPoseFrames + flick; t < kRepStartPoseFrames + 2 * flick; ++t)
    take.frames[t] = sunk;
  for (std::size_t t = 0; t < take.frames.size(); ++t)
    take.frames[t].timestampUs = std::llround(double(t) * kPeriod * 1e6);
  auto counted = countRepetitions(model, take.frames);
  ASSERT_TRUE(counted.has_value());
  EXPECT_EQ(counted->expertCount, 2u);
  EXPECT_EQ(counted->count, 2u);
}

// Horse mane's two sides share most of their motion; a person whose second side leans towards
// the first (each frame of it blended with the first side's frame half a repetition before, two
// parts of that to one of its own) went about as far along both: it is the side the repetition
// expects next, and each repetition is counted against the expert's (read as the first side
// again, one of the two was).
TEST(Repetitions, ASideAsFarAlongBothIsTheOneExpectedNext) {
  const RepetitionModel model = expertOf(Exercise::HorseMane);
  ASSERT_EQ(model.phases, 2u);
  auto [take, truth] = twoCorrectRepetitions(Exercise::HorseMane);
  ASSERT_EQ(truth.repetitions.size(), 2u);
  const std::vector<Skeleton> seen = take.frames;
  for (const RepetitionRange& r : truth.repetitions) {
    const std::size_t half = (r.last - r.first + 1) / 2;
    for (std::size_t t = r.first + half; t <= r.last; ++t)
      for (std::size_t j = 0; j < kJointCount; ++j)
        take.frames[t].position[j] = 0.65 * seen[t - half].position[j] + 0.35 * seen[t].position[j];
  }
  auto counted = countRepetitions(model, take.frames);
  ASSERT_TRUE(counted.has_value());
  EXPECT_EQ(counted->expertCount, 2u);
  // The person's own motion, whose sides are made this alike, repeats every side: it counts 4
  // and is taken (reconciledCount(); doc/tuning.md "Repetitions"), each with its range.
  EXPECT_EQ(counted->repetitions.size(), counted->count);
}

// A marcher who never brings both feet down: from a second standing, the left knee rises, and
// from its top on the legs take turns without a pause, each thigh lowering while the other
// rises, so that both are half lifted as they pass (as the body tracker's legs from depth held
// a low lift between the legs), four times each, then the right comes down. The excursion the
// expert's count opens never closes; the person's own motion repeats, and each of its
// repetitions is ranged over a whole cycle: the full lift of either hip, not the one excursion's
// range (before, the four repetitions had no range).
TEST(Repetitions, ACountThePersonsOwnMotionMadeHasTheRangeOfEachRepetition) {
  const RepetitionModel model = expertOf(Exercise::Marching);
  const Performance user(exerciseClip(Exercise::Marching, false), PersonVariation::fromSeed(4));
  const PoseParams start = user.poseAt(0);
  const double cycle = 3.0, still = 1.0, rise = 0.5;  // seconds
  const int cycles = 4;
  const auto lifted = [&](double w) {  // a leg lifted by the share w of a full march's lift
    LegPose leg = start.legL;
    leg.fwd = float(0.41 * w);
    leg.lift = float(0.43 * w);
    return leg;
  };
  const auto eased = [&](double tau) {  // 0 to 1 over `rise`, a half cosine
    return tau <= 0 ? 0.0 : tau >= rise ? 1.0 : 0.5 * (1 - std::cos(std::numbers::pi * tau / rise));
  };
  // The left at its top after `rise`, then the turns: the right's tops a half cycle after the
  // left's; the last the right's, the fourth of each.
  const double turnsEnd = still + rise + (cycles - 0.5) * cycle;
  const Take take = record(user, turnsEnd + rise + still, [&](double s) {
    PoseParams p = start;
    const double x = s - still - rise;  // into the turns
    const double wave = 0.5 * (1 - std::cos(2 * std::numbers::pi * x / cycle));
    double left = x < 0 ? eased(s - still) : 1 - wave, right = x < 0 ? 0.0 : wave;
    if (s >= turnsEnd) {  // the right, at its top, comes down
      left = 0;
      right = 1 - eased(s - turnsEnd);
    }
    p.legL = lifted(left);
    p.legR = lifted(right);
    return p;
  });
  auto counted = countRepetitions(model, take.frames);
  ASSERT_TRUE(counted.has_value());
  EXPECT_LT(counted->expertCount, counted->count) << "the expert's count is not the one taken";
  ASSERT_EQ(counted->count, std::size_t(cycles));
  // The full lift of each hip, from the frames themselves.
  AngleExtent whole;
  for (const Skeleton& f : take.frames) whole.add(motionAngles(f));
  const MotionAngles full = whole.ranges();
  ASSERT_EQ(counted->repetitions.size(), counted->count);
  for (const RepetitionRange& r : counted->repetitions)
    for (MotionAngle a : {MotionAngle::HipFlexionLeft, MotionAngle::HipFlexionRight})
      EXPECT_NEAR(r.range[std::size_t(a)], full[std::size_t(a)], 3.0)
          << motionAngleName(std::size_t(a)) << " of the repetition from frame " << r.first;
}

TEST(Repetitions, CountingAllocatesNothingPerFrame) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  const RepetitionModel model = expertOf(Exercise::Marching);
  const Performance user(exerciseClip(Exercise::Marching, false), PersonVariation::fromSeed(3));
  const Take take = whole(user, 3);
  RepetitionCounter counter;
  counter.configure(model, 16);
  std::size_t allocations = 0;
  {
    test::AllocationCounter c;
    for (const Skeleton& s : take.frames) counter.push(s);
    allocations = c.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(counter.count(), 3u);
}

}  // namespace
}  // namespace tandem::virt
