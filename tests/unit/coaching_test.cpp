// Coaching in words (SPEC §7.2): the cue a coach would give for each exercise's typical mistake,
// from poses in the body frame (x to the person's right, y up, forward -z); the cues' timing; the
// score's mapping; the routine author's own words in the routine file (format 2, format 1 still
// read).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "alloc_counter.hpp"
#include "core/body_frame.hpp"
#include "core/coaching/coach.hpp"
#include "core/coaching/routine_motion.hpp"
#include "core/coaching/session_score.hpp"
#include "core/grading.hpp"
#include "core/routine_file.hpp"
#include "io/sha256.hpp"
#include "synthetic_person.hpp"

namespace tandem::coaching {
namespace {

constexpr float kPi = 3.14159265f;

Skeleton standing() {
  Skeleton s;
  const auto put = [&](Joint j, float x, float y, float z) {
    s[index(j)] = Vec3(x, y, z);
    s.state[index(j)] = TrackingState::Tracked;
  };
  put(Joint::HipCenter, 0, 0, 0);
  put(Joint::Spine, 0, 0.10f, 0);
  put(Joint::ShoulderCenter, 0, 0.45f, 0);
  put(Joint::Head, 0, 0.65f, 0);
  for (float side : {-1.0f, 1.0f}) {
    const bool left = side < 0;
    put(left ? Joint::ShoulderLeft : Joint::ShoulderRight, 0.18f * side, 0.42f, 0);
    put(left ? Joint::ElbowLeft : Joint::ElbowRight, 0.20f * side, 0.12f, 0);
    put(left ? Joint::WristLeft : Joint::WristRight, 0.21f * side, -0.13f, 0);
    put(left ? Joint::HandLeft : Joint::HandRight, 0.21f * side, -0.21f, 0);
    put(left ? Joint::HipLeft : Joint::HipRight, 0.09f * side, -0.05f, 0);
    put(left ? Joint::KneeLeft : Joint::KneeRight, 0.09f * side, -0.48f, 0);
    put(left ? Joint::AnkleLeft : Joint::AnkleRight, 0.09f * side, -0.90f, 0);
    put(left ? Joint::FootLeft : Joint::FootRight, 0.09f * side, -0.95f, -0.10f);
  }
  return s;
}

// Turns the joints `which` about `pivot` by `degrees` about the body's x axis. Positive: a
// hanging limb swings forward (towards -z) and up, an upright one leans back.
void pitch(Skeleton& s, std::initializer_list<Joint> which, Joint pivot, float degrees) {
  const float a = degrees * kPi / 180;
  const Eigen::AngleAxisf r(a, Vec3::UnitX());
  const Vec3 c = s[index(pivot)];
  for (Joint j : which) s[index(j)] = c + r * (s[index(j)] - c);
}

// Moves joints sideways (towards the person's right: +x).
void shift(Skeleton& s, std::initializer_list<Joint> which, float dx) {
  for (Joint j : which) s[index(j)].x() += dx;
}

std::size_t limbOf(Joint child) { return index(child) - 1; }

// The cue for the user's pose against the expert's, the worst limb given by the grading.
std::string cueFor(const Skeleton& user, const Skeleton& expert, Joint worstChild,
                   std::span<const AuthoredCue> authored = {}) {
  LimbErrors e;
  limbErrors(user, expert, e);
  Cue c;
  c.limb = limbToName(e, limbOf(worstChild));
  c.kind = errorKind(c.limb, e[c.limb]);
  c.bothSides = mirroredToo(e, c.limb, c.kind);
  wordCue(c, expert, authored);
  return std::string(c.text());
}

TEST(CueRules, TheBarCurlsSwingingArmsAreToldByTheUpperArms) {
  // The expert's upper arms hang while the forearms curl; the user's whole arms swing forward.
  Skeleton expert = standing();
  pitch(expert, {Joint::WristLeft, Joint::HandLeft}, Joint::ElbowLeft, 120);
  pitch(expert, {Joint::WristRight, Joint::HandRight}, Joint::ElbowRight, 120);
  Skeleton user = expert;
  pitch(user, {Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft}, Joint::ShoulderLeft, 50);
  pitch(user, {Joint::ElbowRight, Joint::WristRight, Joint::HandRight}, Joint::ShoulderRight, 45);
  // The hand is off the most, but the coach names the upper arms.
  EXPECT_EQ(cueFor(user, expert, Joint::HandLeft), "Keep your upper arms at your sides");
  // One side only.
  Skeleton oneSide = expert;
  pitch(oneSide, {Joint::ElbowRight, Joint::WristRight, Joint::HandRight}, Joint::ShoulderRight, 45);
  EXPECT_EQ(cueFor(oneSide, expert, Joint::HandRight), "Keep your right upper arm at your side");
}

TEST(CueRules, MarchingsLowKneeIsToldToLiftHigher) {
  Skeleton expert = standing();
  pitch(expert, {Joint::KneeLeft, Joint::AnkleLeft, Joint::FootLeft}, Joint::HipLeft, 90);
  pitch(expert, {Joint::AnkleLeft, Joint::FootLeft}, Joint::KneeLeft, -90);  // shin down
  Skeleton user = standing();  // a stiff leg swung forward and a little up
  pitch(user, {Joint::KneeLeft, Joint::AnkleLeft, Joint::FootLeft}, Joint::HipLeft, 35);
  EXPECT_EQ(cueFor(user, expert, Joint::AnkleLeft), "Lift your left knee higher");
}

TEST(CueRules, AKneeBehindTheExpertsIsToldToSinkOnlyInAStance) {
  // The user's right thigh swung back 25 degrees (the knee behind the hip).
  Skeleton user = standing();
  pitch(user, {Joint::KneeRight, Joint::AnkleRight, Joint::FootRight}, Joint::HipRight, -25);
  // Against a marcher's straight standing leg there is nothing to sink into.
  EXPECT_EQ(cueFor(user, standing(), Joint::KneeRight), "Keep your right knee under your hip");
  // Against a stance with the knees bent (the thigh forward 30 degrees, the shin back down).
  Skeleton stance = standing();
  pitch(stance, {Joint::KneeRight, Joint::AnkleRight, Joint::FootRight}, Joint::HipRight, 30);
  pitch(stance, {Joint::AnkleRight, Joint::FootRight}, Joint::KneeRight, -30);
  EXPECT_EQ(cueFor(user, stance, Joint::KneeRight), "Bend your right knee and sink lower");
}

TEST(CueRules, ThePresssLeanBackIsToldToKeepTheBackStraight) {
  Skeleton expert = standing();
  for (Joint j : {Joint::ElbowLeft, Joint::ElbowRight}) expert[index(j)].y() = 0.70f;
  Skeleton user = expert;
  pitch(user,
        {Joint::Spine, Joint::ShoulderCenter, Joint::Head, Joint::ShoulderLeft, Joint::ElbowLeft,
         Joint::WristLeft, Joint::HandLeft, Joint::ShoulderRight, Joint::ElbowRight,
         Joint::WristRight, Joint::HandRight},
        Joint::HipCenter, 18);  // backwards
  EXPECT_EQ(cueFor(user, expert, Joint::Head), "Keep your back straight");
  Skeleton forward = expert;
  pitch(forward, {Joint::Spine, Joint::ShoulderCenter, Joint::Head}, Joint::HipCenter, -25);
  EXPECT_EQ(cueFor(forward, expert, Joint::ShoulderCenter), "Straighten your back");
}

// Tracked from depth, the head's joint can go back further than the trunk leans (here the neck
// is off over twice as much as the upper back): the fault is the back's. A head tilted on an
// upright back is the head's.
TEST(CueRules, ANeckThatFollowsTheLeaningBackIsToldAsTheBack) {
  Skeleton expert = standing();
  for (Joint j : {Joint::ElbowLeft, Joint::ElbowRight}) expert[index(j)].y() = 0.70f;
  Skeleton user = expert;
  pitch(user,
        {Joint::Spine, Joint::ShoulderCenter, Joint::Head, Joint::ShoulderLeft, Joint::ElbowLeft,
         Joint::WristLeft, Joint::HandLeft, Joint::ShoulderRight, Joint::ElbowRight,
         Joint::WristRight, Joint::HandRight},
        Joint::HipCenter, 14);  // backwards
  pitch(user, {Joint::Head}, Joint::ShoulderCenter, 25);  // the head's joint further back
  LimbErrors e;
  limbErrors(user, expert, e);
  ASSERT_LT(e[1].degrees, 0.5f * e[2].degrees) << "the back's error is under half the neck's";
  EXPECT_EQ(cueFor(user, expert, Joint::Head), "Keep your back straight");
  Skeleton nod = expert;
  pitch(nod, {Joint::Head}, Joint::ShoulderCenter, 30);
  EXPECT_EQ(cueFor(nod, expert, Joint::Head), "Keep your head level");
}

// The press's lean as the body tracker reads it: spread along the back, each of its two segments
// under kMinNamedDegrees, and the head's joint far behind: the back's lean, not the head's. A head
// tilted on a back that leans less than half of that is the head's.
TEST(CueRules, ALeanSpreadAlongTheBackIsToldAsTheBackBeforeTheNeck) {
  Skeleton expert = standing();
  for (Joint j : {Joint::ElbowLeft, Joint::ElbowRight}) expert[index(j)].y() = 0.70f;
  const auto leaning = [&](float lowerBack, float upperBack, float neck) {
    Skeleton user = expert;
    pitch(user,
          {Joint::Spine, Joint::ShoulderCenter, Joint::Head, Joint::ShoulderLeft,
           Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft, Joint::ShoulderRight,
           Joint::ElbowRight, Joint::WristRight, Joint::HandRight},
          Joint::HipCenter, lowerBack);
    pitch(user,
          {Joint::ShoulderCenter, Joint::Head, Joint::ShoulderLeft, Joint::ElbowLeft,
           Joint::WristLeft, Joint::HandLeft, Joint::ShoulderRight, Joint::ElbowRight,
           Joint::WristRight, Joint::HandRight},
          Joint::Spine, upperBack - lowerBack);
    pitch(user, {Joint::Head}, Joint::ShoulderCenter, neck - upperBack);
    return user;
  };
  const Skeleton depthLean = leaning(8, 10.5f, 34);
  LimbErrors e;
  limbErrors(depthLean, expert, e);
  ASSERT_LT(e[0].degrees, kMinNamedDegrees);
  ASSERT_LT(e[1].degrees, kMinNamedDegrees);
  EXPECT_EQ(cueFor(depthLean, expert, Joint::Head), "Keep your back straight");
  EXPECT_EQ(cueFor(leaning(3, 5, 34), expert, Joint::Head), "Keep your head level");
}

TEST(CueRules, TheHorseStancesNarrowFeetAreToldToStepWider) {
  Skeleton expert = standing();
  shift(expert, {Joint::KneeLeft, Joint::AnkleLeft, Joint::FootLeft}, -0.25f);
  shift(expert, {Joint::KneeRight, Joint::AnkleRight, Joint::FootRight}, 0.25f);
  expert[index(Joint::KneeLeft)].y() += 0.1f;
  expert[index(Joint::KneeRight)].y() += 0.1f;
  Skeleton user = expert;  // knees out as far, feet at hip width
  shift(user, {Joint::AnkleLeft, Joint::FootLeft}, 0.25f);
  shift(user, {Joint::AnkleRight, Joint::FootRight}, -0.25f);
  EXPECT_EQ(cueFor(user, expert, Joint::AnkleLeft), "Step your feet wider apart");
}

TEST(CueRules, ABendIsToldAsBendOrStraighten) {
  Skeleton expert = standing();
  pitch(expert, {Joint::WristLeft, Joint::HandLeft}, Joint::ElbowLeft, 90);
  Skeleton user = standing();  // the arm left straight
  EXPECT_EQ(cueFor(user, expert, Joint::WristLeft), "Bend your left elbow more");
  EXPECT_EQ(cueFor(expert, user, Joint::WristLeft), "Straighten your left arm");
}

TEST(CueRules, AnArmHeldLowIsToldToRiseToShoulderHeight) {
  Skeleton expert = standing();  // arms raised sideways to shoulder height
  expert[index(Joint::ElbowLeft)] = Vec3(-0.48f, 0.42f, 0);
  expert[index(Joint::WristLeft)] = Vec3(-0.73f, 0.42f, 0);
  expert[index(Joint::HandLeft)] = Vec3(-0.81f, 0.42f, 0);
  Skeleton user = expert;
  user[index(Joint::ElbowLeft)] = Vec3(-0.42f, 0.25f, 0);
  user[index(Joint::WristLeft)] = Vec3(-0.62f, 0.10f, 0);
  user[index(Joint::HandLeft)] = Vec3(-0.68f, 0.05f, 0);
  EXPECT_EQ(cueFor(user, expert, Joint::WristLeft), "Raise your left arm to shoulder height");
}

TEST(CueRules, TheAuthorsWordsReplaceTheBoxs) {
  Skeleton expert = standing();
  pitch(expert, {Joint::WristLeft, Joint::HandLeft}, Joint::ElbowLeft, 120);
  pitch(expert, {Joint::WristRight, Joint::HandRight}, Joint::ElbowRight, 120);
  Skeleton user = expert;
  pitch(user, {Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft}, Joint::ShoulderLeft, 50);
  const AuthoredCue own[] = {{limbOf(Joint::ElbowRight), CueKind::Forward, "Elbows glued to your ribs"}};
  // For the right upper arm only: the left one keeps the box's words.
  EXPECT_EQ(cueFor(user, expert, Joint::HandLeft, own), "Keep your left upper arm at your side");
  pitch(user, {Joint::ElbowRight, Joint::WristRight, Joint::HandRight}, Joint::ShoulderRight, 50);
  EXPECT_EQ(cueFor(user, expert, Joint::HandLeft, own), "Elbows glued to your ribs");
}

// ---- timing ---------------------------------------------------------------------------------

struct Session {
  Skeleton expert = standing();
  Skeleton user = standing();
  LimbScores live{};
  JointCosts liveCosts{};  // the grading's live cost per joint (zero: no floor applies)
  std::vector<RoutineStep> steps;
  Coach coach;
  std::int64_t nowUs = 0;
  std::size_t match = 0;
  std::vector<std::string> said;  // every new cue, with its time in frames

  Session() {
    live.fill(0.9f);
    coach.setRoutine(steps, 3000, {});
    coach.reset(-kWarmUpUs);  // past the session's first seconds
  }
  void withSteps(std::vector<RoutineStep> s) {
    steps = std::move(s);
    coach.setRoutine(steps, 3000, {});
  }
  void frames(std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      nowUs += 33'333;
      ++match;
      if (coach.update({user, expert, live, match, nowUs, &liveCosts}))
        said.push_back(std::to_string(nowUs / 33'333) + ": " + std::string(coach.current().text()));
    }
  }
  void swingRightArm(float z) {
    user = standing();
    pitch(user, {Joint::ElbowRight, Joint::WristRight, Joint::HandRight}, Joint::ShoulderRight, 50);
    live[limbOf(Joint::HandRight)] = z;
  }
};

TEST(Coach, TellsAnErrorOnlyOnceItHasLastedASecond) {
  Session s;
  s.swingRightArm(0.1f);
  s.frames(28);
  EXPECT_TRUE(s.coach.current().empty()) << "not before a second";
  s.frames(4);
  ASSERT_EQ(s.said.size(), 1u);
  EXPECT_EQ(s.coach.current().text(), "Keep your right upper arm at your side");
  EXPECT_EQ(s.coach.current().limb, limbOf(Joint::ElbowRight));
  // It stays while the error lasts, and is not said again.
  s.frames(200);
  EXPECT_EQ(s.said.size(), 1u);
  EXPECT_FALSE(s.coach.current().empty());
  // Corrected: gone after it was shown long enough.
  s.user = standing();
  s.live.fill(0.9f);
  s.frames(40);
  EXPECT_TRUE(s.coach.current().empty());
  EXPECT_EQ(s.coach.mainAdvice().text(), "Keep your right upper arm at your side");
}

TEST(Coach, AShortErrorOrAScoreAboveTheLineSaysNothing) {
  Session s;
  for (int i = 0; i < 10; ++i) {
    s.swingRightArm(0.1f);
    s.frames(20);  // 0.67 s
    s.user = standing();
    s.live.fill(0.9f);
    s.frames(20);
  }
  s.swingRightArm(0.55f);  // visible, but the grading does not call it off
  s.frames(120);
  for (const std::string& w : s.said) EXPECT_NE(w.find(kPraiseText), std::string::npos) << w;
  EXPECT_EQ(s.coach.correctionsGiven(), 0u);
  // The result's advice still knows what was off most.
  EXPECT_EQ(s.coach.mainAdvice().text(), "Keep your right upper arm at your side");
}

TEST(Coach, AnArmsErrorMovingBetweenItsSegmentsIsToldOnceItHasLastedASecond) {
  // The swing named now at the upper arm, now at the forearm (bent forward alone), a third of a
  // second each: on one limb it never lasts a second, on the arm it does.
  Session s;
  Skeleton bentForward = standing();
  pitch(bentForward, {Joint::WristRight, Joint::HandRight}, Joint::ElbowRight, 60);
  for (int i = 0; i < 4 && s.said.empty(); ++i) {
    s.swingRightArm(0.1f);
    s.frames(10);
    s.user = bentForward;
    s.frames(10);
  }
  ASSERT_EQ(s.said.size(), 1u);
  EXPECT_EQ(s.said[0], "32: Keep your right upper arm at your side") << "the arm's top is told";
  // Named at one arm, then at both (the left swinging too), by turns: one error.
  Session both;
  for (int i = 0; i < 4 && both.said.empty(); ++i) {
    both.swingRightArm(0.1f);
    both.frames(10);
    pitch(both.user, {Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft}, Joint::ShoulderLeft, 50);
    both.frames(10);
  }
  ASSERT_EQ(both.said.size(), 1u);
  EXPECT_EQ(both.said[0], "32: Keep your upper arms at your sides");
  // The same turns between the two arms are two errors, each shorter than a second.
  Session t;
  for (int i = 0; i < 8; ++i) {
    t.live.fill(0.9f);
    t.swingRightArm(0.1f);
    t.frames(10);
    t.user = standing();
    pitch(t.user, {Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft}, Joint::ShoulderLeft, 50);
    t.live.fill(0.9f);
    t.live[limbOf(Joint::HandLeft)] = 0.1f;
    t.frames(10);
  }
  EXPECT_TRUE(t.said.empty()) << t.said.front();
}

TEST(Coach, TheAdviceIsTheArmOffMostOftenHoweverItsErrorIsNamedFrameByFrame) {
  // The neck tilted back for 60 frames, the right arm off for 80: 40 swung forward (the upper
  // arm), 40 with the forearm bent forward alone. The arm was off most.
  Session s;
  s.user = standing();
  pitch(s.user, {Joint::Head}, Joint::ShoulderCenter, 30);
  s.live[limbOf(Joint::Head)] = 0.1f;
  s.frames(60);
  s.live.fill(0.9f);
  s.swingRightArm(0.1f);
  s.frames(40);
  s.user = standing();
  pitch(s.user, {Joint::WristRight, Joint::HandRight}, Joint::ElbowRight, 60);
  s.frames(40);
  EXPECT_EQ(s.coach.mainAdvice().text(), "Keep your right upper arm at your side");
}

TEST(Coach, SaysNothingOfALimbThatIsNotSeenWell) {
  Session s;
  s.swingRightArm(0.1f);
  s.user.state[index(Joint::ElbowRight)] = TrackingState::Inferred;
  s.frames(90);
  EXPECT_TRUE(s.said.empty());
  // Seen again: its second starts from there.
  s.user.state[index(Joint::ElbowRight)] = TrackingState::Tracked;
  s.frames(25);
  EXPECT_TRUE(s.said.empty());
  s.frames(10);
  EXPECT_EQ(s.said.size(), 1u);
}

TEST(Coach, SaysNothingOfAnErrorWithinTheTrackersFloor) {
  // The right hand off, its live cost 0.3 where the tracker's own errors cost the expert 0.4:
  // as much the tracker's as the person's, never told (the states say Tracked throughout).
  const std::size_t hand = index(Joint::HandRight);
  JointCosts floor{};
  floor[hand] = 0.4f;
  Session s;
  s.coach.setTrackerFloor(floor);
  s.swingRightArm(0.1f);
  s.liveCosts[hand] = 0.3f;
  s.frames(90);
  EXPECT_TRUE(s.said.empty()) << s.said.front();
  // Above the floor: told once it has lasted a second from there.
  s.liveCosts[hand] = 0.6f;
  s.frames(25);
  EXPECT_TRUE(s.said.empty());
  s.frames(10);
  ASSERT_EQ(s.said.size(), 1u);
  EXPECT_EQ(s.coach.current().text(), "Keep your right upper arm at your side");
  // From skeletons the floor is zero: the same error is told as before.
  Session skeletons;
  skeletons.coach.setTrackerFloor(JointCosts{});
  skeletons.swingRightArm(0.1f);
  skeletons.liveCosts[hand] = 0.3f;
  skeletons.frames(35);
  EXPECT_EQ(skeletons.said.size(), 1u);
}

TEST(Coach, DoesNotNameALimbWithinTheTrackersFloorForAnothersError) {
  // The right leg lifted forward, its foot scored off above its floor; the shin and the thigh
  // the chain would name for it are within their floors (0.3 under 0.4): nothing is told.
  JointCosts floor{};
  floor[index(Joint::KneeRight)] = floor[index(Joint::AnkleRight)] = 0.4f;
  Session s;
  s.coach.setTrackerFloor(floor);
  pitch(s.user, {Joint::KneeRight, Joint::AnkleRight, Joint::FootRight}, Joint::HipRight, 40);
  s.live[limbOf(Joint::FootRight)] = 0.1f;
  s.liveCosts[index(Joint::FootRight)] = 0.3f;
  s.liveCosts[index(Joint::KneeRight)] = s.liveCosts[index(Joint::AnkleRight)] = 0.3f;
  s.frames(60);
  EXPECT_TRUE(s.said.empty()) << s.said.front();
  // One segment above its floor, the other within: the one cue names the segment above.
  auto toldAbove = [&](Joint above) {
    Session one;
    one.coach.setTrackerFloor(floor);
    one.user = s.user;
    one.live = s.live;
    one.liveCosts = s.liveCosts;
    one.liveCosts[index(above)] = 0.6f;
    one.frames(35);
    EXPECT_EQ(one.said.size(), 1u);
    return one.coach.current().limb;
  };
  EXPECT_EQ(toldAbove(Joint::KneeRight), limbOf(Joint::KneeRight));    // the thigh
  EXPECT_EQ(toldAbove(Joint::AnkleRight), limbOf(Joint::AnkleRight));  // the shin: the walk stops
}

TEST(Coach, ComparesTheLiveCostWithTheTrackersFloorAtTheMatchedFrame) {
  // The expert's own live cost through the tracker at the right hand: 0.5 in frames 0-99 (where
  // the tracker loses the hand), 0.1 from frame 100. The person's 0.3 is the tracker's in the
  // first stretch and the person's in the second, whatever the session's floor (0.4) says.
  const std::size_t hand = index(Joint::HandRight);
  JointCosts session{};
  session[hand] = 0.4f;
  std::vector<JointCosts> perFrame(200, JointCosts{});
  for (std::size_t k = 0; k < perFrame.size(); ++k) perFrame[k][hand] = k < 100 ? 0.5f : 0.1f;
  Session s;
  s.coach.setTrackerFloor(session);
  s.coach.setTrackerLiveFloor(perFrame);
  s.swingRightArm(0.1f);
  s.liveCosts[hand] = 0.3f;
  s.frames(90);  // matched to frames 1-90
  EXPECT_TRUE(s.said.empty()) << s.said.front();
  s.frames(45);  // on past frame 100 for more than a second
  ASSERT_EQ(s.said.size(), 1u);
  EXPECT_EQ(s.coach.current().text(), "Keep your right upper arm at your side");
  // With the session's floor alone, the same is never told.
  Session whole;
  whole.coach.setTrackerFloor(session);
  whole.swingRightArm(0.1f);
  whole.liveCosts[hand] = 0.3f;
  whole.frames(135);
  EXPECT_TRUE(whole.said.empty()) << whole.said.front();
  // Within the floor of the frame, a step is praised though a limb's score is off.
  Session praised;
  praised.withSteps({{0, 89, "one"}, {90, 199, "two"}});
  praised.coach.setTrackerLiveFloor(perFrame);
  praised.swingRightArm(0.1f);
  praised.liveCosts[hand] = 0.3f;
  praised.frames(90);
  ASSERT_EQ(praised.said.size(), 1u);
  EXPECT_EQ(praised.coach.current().kind, CueKind::Praise);
}

TEST(Coach, TellsNoNewCorrectionPastTheRoutinesEnd) {
  // A 200-frame routine: an error from frame 180 lasts its second only once the warping path has
  // reached the routine's last frames, too late to act on.
  Session late;
  late.coach.setRoutine(late.steps, 200, {});
  late.frames(180);
  late.swingRightArm(0.1f);
  late.frames(50);
  EXPECT_TRUE(late.said.empty()) << late.said.front();
  // The same error from frame 100 is told.
  Session early;
  early.coach.setRoutine(early.steps, 200, {});
  early.frames(100);
  early.swingRightArm(0.1f);
  early.frames(35);
  ASSERT_EQ(early.said.size(), 1u);
  EXPECT_EQ(early.coach.current().text(), "Keep your right upper arm at your side");
}

TEST(Coach, GivesAtMostOneNewCueEveryFewSeconds) {
  Session s;
  s.swingRightArm(0.1f);
  s.frames(40);
  ASSERT_EQ(s.said.size(), 1u);
  // Another error at once: it waits for the gap since the last new cue.
  s.user = standing();
  s.live.fill(0.9f);
  Skeleton low = standing();
  pitch(low, {Joint::Spine, Joint::ShoulderCenter, Joint::Head}, Joint::HipCenter, -25);
  for (std::size_t j = 1; j < kJointCount; ++j) s.user[j] = low[j];
  s.live[limbOf(Joint::ShoulderCenter)] = 0.1f;
  const std::int64_t first = s.coach.current().timeUs;
  s.frames(60);
  EXPECT_EQ(s.said.size(), 1u);
  s.frames(90);
  ASSERT_EQ(s.said.size(), 2u);
  EXPECT_GE(s.coach.current().timeUs - first, kMinGapUs);
  EXPECT_EQ(s.coach.current().text(), "Straighten your back");
}

TEST(Coach, PraisesAStepDoneWellAndNotOneWithAnError) {
  Session s;
  s.withSteps({{0, 149, "one"}, {150, 299, "two"}, {300, 449, "three"}});
  s.frames(150);
  ASSERT_EQ(s.said.size(), 1u);
  EXPECT_EQ(s.coach.current().text(), kPraiseText);
  EXPECT_EQ(s.coach.current().kind, CueKind::Praise);
  // The second step goes wrong: a correction, no praise at its end.
  s.swingRightArm(0.1f);
  s.frames(140);
  ASSERT_EQ(s.said.size(), 2u);
  EXPECT_NE(s.said[1].find("upper arm"), std::string::npos) << s.said[1];
  // The last step well again: "Well done" (the gap since the correction has passed).
  s.user = standing();
  s.live.fill(0.9f);
  s.frames(160);
  ASSERT_EQ(s.said.size(), 3u);
  EXPECT_EQ(s.coach.current().text(), kLastPraiseText);
  EXPECT_EQ(s.coach.stepsDone(), 3u);
}

// A swing shorter than the second a cue waits for, each repetition, or a limb never seen well: no
// cue can be told, and still the step was not done well: no praise at its end.
// The press's lean as the body tracker reads it (each back segment under kMinNamedDegrees, the
// neck 34 degrees back, the neck scoring worst): told as the back once it has lasted.
TEST(Coach, TellsTheBackForALeanSpreadAlongItThatShowsAtTheNeck) {
  Session s;
  for (Joint j : {Joint::ElbowLeft, Joint::ElbowRight}) s.expert[index(j)].y() = 0.70f;
  s.user = s.expert;
  pitch(s.user,
        {Joint::Spine, Joint::ShoulderCenter, Joint::Head, Joint::ShoulderLeft, Joint::ElbowLeft,
         Joint::WristLeft, Joint::HandLeft, Joint::ShoulderRight, Joint::ElbowRight,
         Joint::WristRight, Joint::HandRight},
        Joint::HipCenter, 8);
  pitch(s.user,
        {Joint::ShoulderCenter, Joint::Head, Joint::ShoulderLeft, Joint::ElbowLeft,
         Joint::WristLeft, Joint::HandLeft, Joint::ShoulderRight, Joint::ElbowRight,
         Joint::WristRight, Joint::HandRight},
        Joint::Spine, 2.5f);
  pitch(s.user, {Joint::Head}, Joint::ShoulderCenter, 23.5f);
  s.live[limbOf(Joint::Head)] = 0.3f;
  s.frames(60);
  ASSERT_EQ(s.said.size(), 1u);
  EXPECT_NE(s.said.front().find("Keep your back straight"), std::string::npos) << s.said.front();
  // Upright again for five seconds, then the next lean shows at the neck alone for its first
  // seconds: the back's lean still, in the cue and in the advice.
  s.user = s.expert;
  s.live.fill(0.9f);
  s.frames(150);
  s.user = s.expert;
  pitch(s.user, {Joint::Head}, Joint::ShoulderCenter, 34);
  s.live[limbOf(Joint::Head)] = 0.3f;
  s.frames(150);
  ASSERT_EQ(s.said.size(), 2u);
  EXPECT_NE(s.said.back().find("Keep your back straight"), std::string::npos) << s.said.back();
  EXPECT_EQ(s.coach.mainAdvice().text(), "Keep your back straight");
}

// Tracked from depth a forward lean may show at the upper back while the lower back, which the
// chain names for it, reads a sideways tilt of the tracker's: the back is told as one, by the
// line from the hips to the shoulders, and that leans forward.
TEST(Coach, TellsTheBackByItsWholeLineWhereItsSegmentsReadDifferentWays) {
  Session s;
  s.user = s.expert;
  const Vec3 spine = s.user[index(Joint::Spine)];
  const float upper = (s.user[index(Joint::ShoulderCenter)] - spine).norm();
  const float lower = (spine - s.user[index(Joint::HipCenter)]).norm();
  const float tilt = 15 * kPi / 180, lean = 20 * kPi / 180;
  const Vec3 newSpine = s.user[index(Joint::HipCenter)] +
                        lower * Vec3(std::sin(tilt), std::cos(tilt), 0);  // to the right
  const Vec3 newShoulders = newSpine + upper * Vec3(0, std::cos(lean), -std::sin(lean));  // forward
  const Vec3 carried = newShoulders - s.user[index(Joint::ShoulderCenter)];
  for (std::size_t j = index(Joint::ShoulderCenter); j <= index(Joint::HandRight); ++j)
    s.user[j] += carried;
  s.user[index(Joint::Spine)] = newSpine;
  LimbErrors e;
  limbErrors(s.user, s.expert, e);
  ASSERT_EQ(limbToName(e, limbOf(Joint::ShoulderCenter)), limbOf(Joint::Spine));
  ASSERT_EQ(errorKind(limbOf(Joint::Spine), e[limbOf(Joint::Spine)]), CueKind::Wide);
  EXPECT_EQ(errorKind(limbOf(Joint::Spine), toldError(e, limbOf(Joint::Spine))), CueKind::Forward);
  s.live[limbOf(Joint::ShoulderCenter)] = 0.2f;
  s.frames(35);
  ASSERT_EQ(s.said.size(), 1u);
  EXPECT_EQ(s.coach.current().text(), "Straighten your back");
}

// Brush knee's mistake: the trunk leans 18 degrees forward of the expert's while the brushing
// left hand stops at the belly, the elbow bent. The grading scores the forearm lower than the
// back (the arm's error is the larger chord); a coach tells the lean first, the back carrying
// the arm.
struct LeanWithBentArm : Session {
  LeanWithBentArm() {
    pitch(user,
          {Joint::Spine, Joint::ShoulderCenter, Joint::Head, Joint::ShoulderLeft, Joint::ElbowLeft,
           Joint::WristLeft, Joint::HandLeft, Joint::ShoulderRight, Joint::ElbowRight,
           Joint::WristRight, Joint::HandRight},
          Joint::HipCenter, -18);  // forward
    pitch(user, {Joint::WristLeft, Joint::HandLeft}, Joint::ElbowLeft, 80);
    live[limbOf(Joint::ShoulderCenter)] = 0.3f;
    live[limbOf(Joint::WristLeft)] = 0.1f;
  }
};

TEST(Coach, TellsALeanBeforeTheArmTheBackCarries) {
  LeanWithBentArm s;
  s.frames(35);
  ASSERT_EQ(s.said.size(), 1u);
  EXPECT_EQ(s.coach.current().text(), "Straighten your back");
  EXPECT_EQ(s.coach.mainAdvice().text(), "Straighten your back");
  // Upright again, the arm still bent: then the arm is told.
  LeanWithBentArm arm;
  arm.user = standing();
  pitch(arm.user, {Joint::WristLeft, Joint::HandLeft}, Joint::ElbowLeft, 80);
  arm.frames(35);
  ASSERT_EQ(arm.said.size(), 1u);
  EXPECT_EQ(arm.coach.current().text(), "Straighten your left arm");
  // A back the grading does not call off is not told for its few degrees either.
  LeanWithBentArm slight;
  slight.live[limbOf(Joint::ShoulderCenter)] = 0.6f;
  slight.frames(35);
  ASSERT_EQ(slight.said.size(), 1u);
  EXPECT_EQ(slight.coach.current().text(), "Straighten your left arm");
}

TEST(Coach, TellsALeanAboveItsFloorWhereTheWorstLimbIsWithinItsOwn) {
  // Seen through the tracker: the right thigh scores lowest, within its floor (the tracker's
  // own error on the expert), which silences the frame; the back leans above its floor.
  JointCosts floor{};
  floor[index(Joint::KneeRight)] = 0.4f;
  floor[index(Joint::ShoulderCenter)] = 0.05f;
  LeanWithBentArm s;
  s.coach.setTrackerFloor(floor);
  s.live[limbOf(Joint::KneeRight)] = 0.05f;
  s.liveCosts[index(Joint::KneeRight)] = 0.3f;
  s.liveCosts[index(Joint::ShoulderCenter)] = 0.2f;
  s.frames(35);
  ASSERT_EQ(s.said.size(), 1u);
  EXPECT_EQ(s.coach.current().text(), "Straighten your back");
  // The lean within its floor too: nothing is told.
  LeanWithBentArm within;
  within.coach.setTrackerFloor(floor);
  within.live = s.live;
  within.liveCosts = s.liveCosts;
  within.liveCosts[index(Joint::ShoulderCenter)] = 0.04f;
  within.frames(60);
  EXPECT_TRUE(within.said.empty()) << within.said.front();
}

TEST(Coach, DoesNotPraiseAStepWithAnErrorItCouldNotTell) {
  Session s;
  s.withSteps({{0, 299, "one"}, {300, 599, "two"}});
  for (int rep = 0; rep < 7; ++rep) {
    s.swingRightArm(0.1f);
    s.frames(20);  // 0.67 s
    s.user = standing();
    s.live.fill(0.9f);
    s.frames(20);
  }
  s.frames(20);
  EXPECT_EQ(s.coach.stepsDone(), 1u);
  EXPECT_TRUE(s.said.empty()) << s.said.front();
  s.swingRightArm(0.1f);
  s.user.state[index(Joint::ElbowRight)] = TrackingState::Inferred;
  s.frames(300);
  EXPECT_EQ(s.coach.stepsDone(), 2u);
  EXPECT_TRUE(s.said.empty()) << s.said.front();
}

// A marcher's knee lifted too little (the user's leg stiff and a little forward) while the
// expert's is up: the thigh and shin scored off. Between the lifts both stand, while the live
// score, which forgets in seconds, still holds the leg off.
struct March : Session {
  void lift(Joint hip, Joint knee, Joint ankle, Joint foot, int n, float shinScore = 0.1f) {
    expert = standing();
    pitch(expert, {knee, ankle, foot}, hip, 90);
    pitch(expert, {ankle, foot}, knee, -90);
    user = standing();
    pitch(user, {knee, ankle, foot}, hip, 35);
    live[limbOf(knee)] = 0.2f;
    live[limbOf(ankle)] = shinScore;  // the worst limb
    frames(static_cast<std::size_t>(n));
    stand(0);
  }
  void stand(int n) {  // the pose at the expert's, the leg still off by the live score
    expert = user = standing();
    frames(static_cast<std::size_t>(n));
  }
};

TEST(Coach, TellsAKneeThatShowsLowForUnderASecondEachLiftWhileTheLegStaysOff) {
  // Each lift shows 0.6 s (the warping path waits at the lift's start, then goes on past it):
  // on the frame's error alone it never lasts a second; the leg stays off throughout.
  March m;
  for (int rep = 0; rep < 3 && m.said.empty(); ++rep) {
    m.lift(Joint::HipLeft, Joint::KneeLeft, Joint::AnkleLeft, Joint::FootLeft, 18);
    m.stand(45);
  }
  ASSERT_EQ(m.said.size(), 1u);
  EXPECT_EQ(m.said[0], "78: Lift your left knee higher") << "a second shown, in the second lift";
  // The same lifts with the leg back on between them (scored well): each error is over.
  March well;
  for (int rep = 0; rep < 4; ++rep) {
    well.lift(Joint::HipLeft, Joint::KneeLeft, Joint::AnkleLeft, Joint::FootLeft, 18);
    well.live.fill(0.9f);
    well.stand(45);
  }
  EXPECT_EQ(well.coach.correctionsGiven(), 0u) << well.said.front();
}

TEST(Coach, TellsBothKneesWhenEachIsLiftedTooLittleInTurn) {
  // Left, then right, each shown 0.6 s, both legs off between: one fault of both legs.
  March m;
  m.lift(Joint::HipLeft, Joint::KneeLeft, Joint::AnkleLeft, Joint::FootLeft, 18);
  m.stand(30);
  m.lift(Joint::HipRight, Joint::KneeRight, Joint::AnkleRight, Joint::FootRight, 18, 0.05f);
  m.stand(30);
  ASSERT_EQ(m.said.size(), 1u);
  EXPECT_NE(m.said[0].find("Lift your knees higher"), std::string::npos) << m.said[0];
}

TEST(Coach, DoesNotPraiseAStepWhileALegThatShowedItsErrorIsStillOff) {
  // A knee lifted too little for 0.6 s, the leg still off after it; then a moment's swing of an
  // arm, over before the step's end. The leg's error is not over: no praise at the step's end, and
  // the next low lift is told once the leg's error has shown a second in all.
  March m;
  m.withSteps({{0, 69, "one"}, {70, 299, "two"}});
  m.frames(10);
  m.lift(Joint::HipLeft, Joint::KneeLeft, Joint::AnkleLeft, Joint::FootLeft, 18);
  m.stand(12);
  m.swingRightArm(0.05f);
  m.frames(6);
  m.user = standing();
  m.live[limbOf(Joint::HandRight)] = 0.9f;
  m.frames(25);
  EXPECT_EQ(m.coach.stepsDone(), 1u);
  EXPECT_TRUE(m.said.empty()) << m.said.front();
  m.lift(Joint::HipLeft, Joint::KneeLeft, Joint::AnkleLeft, Joint::FootLeft, 18);
  ASSERT_EQ(m.said.size(), 1u);
  EXPECT_NE(m.said[0].find("Lift your left knee higher"), std::string::npos) << m.said[0];
}

TEST(Coach, PraisesAStepWhoseScoreStillRemembersAMomentsError) {
  // 0.3 s of a swing at the step's start, then the arm at the expert's while its live score
  // stays under the line for two seconds more (the grading's forgetting): the step was done well.
  Session s;
  s.withSteps({{0, 119, "one"}, {120, 239, "two"}});
  s.frames(1);
  s.swingRightArm(0.1f);
  s.frames(9);
  s.user = standing();
  s.live[limbOf(Joint::HandRight)] = 0.3f;
  s.frames(60);
  s.live.fill(0.9f);
  s.frames(60);
  ASSERT_EQ(s.said.size(), 1u);
  EXPECT_EQ(s.said[0], "114: " + std::string(kPraiseText)) << "at the step's end";
  // The same step with the swing shown a second in all: no praise.
  Session t;
  t.withSteps({{0, 119, "one"}, {120, 239, "two"}});
  for (int rep = 0; rep < 4; ++rep) {
    t.swingRightArm(0.1f);
    t.frames(9);
    t.user = standing();
    t.live.fill(0.9f);
    t.frames(21);
  }
  t.frames(10);
  for (const std::string& w : t.said) EXPECT_EQ(w.find(kPraiseText), std::string::npos) << w;
}

// The expert's motion by hand: moving in every frame but holding in frames [holdFrom, holdTo),
// and keeping the limbs of stillMask still everywhere.
RoutineMotion motionOf(std::size_t frames, std::size_t holdFrom, std::size_t holdTo,
                       std::uint32_t stillMask) {
  RoutineMotion m;
  m.movingBefore.assign(frames + 1, 0);
  for (std::size_t k = 0; k < frames; ++k)
    m.movingBefore[k + 1] = m.movingBefore[k] + ((k >= holdFrom && k < holdTo) ? 0u : 1u);
  m.stillLimbs.assign(frames, stillMask);
  return m;
}

// A person whose match advances by `perFrame` expert frames per frame, on average.
std::vector<std::string> atPace(Session& s, const RoutineMotion& m, float perFrame, int n) {
  s.coach.setRoutine(s.steps, 3000, {}, &m);
  s.match = 100;
  float exact = 100;
  for (int k = 0; k < n; ++k) {
    exact += perFrame;
    s.match = static_cast<std::size_t>(exact) - 1;  // frames() adds one
    s.frames(1);
  }
  return s.said;
}

bool saidAny(const std::vector<std::string>& said, std::string_view words) {
  for (const std::string& w : said)
    if (w.find(words) != std::string::npos) return true;
  return false;
}

TEST(Coach, TellsAPersonAheadOfTheExpertToSlowDown) {
  Session s;
  const RoutineMotion m = motionOf(3000, 3000, 3000, 0);
  EXPECT_TRUE(saidAny(atPace(s, m, 2.0f, 300), "Slow down")) << "twice the expert's pace";
  Session right;
  EXPECT_FALSE(saidAny(atPace(right, m, 1.2f, 300), "Slow down")) << "a little faster is fine";
}

TEST(Coach, TellsAPersonBehindTheExpertToSpeedUp) {
  Session s;
  const RoutineMotion m = motionOf(3000, 3000, 3000, 0);
  EXPECT_TRUE(saidAny(atPace(s, m, 0.4f, 300), "Speed up")) << "under half the expert's pace";
  Session right;
  EXPECT_FALSE(saidAny(atPace(right, m, 0.8f, 300), "Speed up")) << "a little slower is fine";
}

TEST(Coach, APathThatWaitedThenWentOnAtThePaceIsNotSlow) {
  // The match held a second (the person set off after the expert), then went on at 0.85 of the
  // expert's pace for two (as a correct bar curl's did): under half the pace over the window
  // for more than a second, but not in each half of it.
  const RoutineMotion m = motionOf(3000, 3000, 3000, 0);
  Session s;
  s.coach.setRoutine(s.steps, 3000, {}, &m);
  float exact = 200;
  for (int k = 0; k < 400; ++k) {
    if (k % 90 >= 30) exact += 0.85f;
    s.match = static_cast<std::size_t>(exact) - 1;  // frames() adds one
    s.frames(1);
  }
  EXPECT_FALSE(saidAny(s.said, "Speed up")) << s.said.front();
}

TEST(Coach, JudgesThePaceOnlyWhereTheExpertMoves) {
  // The open end's match through a hold of the expert (frames 150-450): it waits, then jumps.
  Session s;
  const RoutineMotion m = motionOf(3000, 150, 450, 0);
  EXPECT_FALSE(saidAny(atPace(s, m, 2.0f, 160), "Slow down"));
  Session waiting;  // the match waiting at a hold's start (frames 90-450)
  const RoutineMotion holdAhead = motionOf(3000, 90, 450, 0);
  EXPECT_FALSE(saidAny(atPace(waiting, holdAhead, 0.2f, 300), "Speed up"));
  // The match at the expert's pace, then waiting three frames before a hold (from frame 200) for
  // five seconds: the person is in the hold already.
  Session beforeHold;
  const RoutineMotion holdAt200 = motionOf(3000, 200, 450, 0);
  beforeHold.coach.setRoutine(beforeHold.steps, 3000, {}, &holdAt200);
  for (int k = 0; k < 250; ++k) {
    beforeHold.match = std::min<std::size_t>(100 + static_cast<std::size_t>(k), 197) - 1;
    beforeHold.frames(1);  // frames() adds one
  }
  EXPECT_FALSE(saidAny(beforeHold.said, "Speed up")) << beforeHold.said.front();
  // Without the expert's motion nothing is said of the pace.
  Session unknown;
  unknown.coach.setRoutine(unknown.steps, 3000, {});
  for (int k = 0; k < 300; ++k) {
    unknown.match += 1;
    unknown.frames(1);
  }
  EXPECT_FALSE(saidAny(unknown.said, "Slow down"));
}

// Swings the joints about pivot by +-amplitude degrees, a period every 20 frames.
void rock(Session& s, std::initializer_list<Joint> which, Joint pivot, float amplitude, int n) {
  for (int k = 0; k < n; ++k) {
    s.user = s.expert;
    pitch(s.user, which, pivot, amplitude * std::sin(2 * kPi * static_cast<float>(k) / 20));
    s.frames(1);
  }
}

TEST(Coach, TellsALimbTheExpertHoldsStillToKeepStill) {
  const std::uint32_t allStill = (1u << kLimbCount) - 1;
  const RoutineMotion m = motionOf(3000, 3000, 3000, allStill);
  Session s;
  s.coach.setRoutine(s.steps, 3000, {}, &m);
  s.live[limbOf(Joint::Spine)] = 0.1f;  // the grading calls the back off
  rock(s, {Joint::Spine, Joint::ShoulderCenter, Joint::Head, Joint::ShoulderLeft,
           Joint::ShoulderRight, Joint::ElbowLeft, Joint::ElbowRight, Joint::WristLeft,
           Joint::WristRight, Joint::HandLeft, Joint::HandRight},
       Joint::HipCenter, 30, 90);
  ASSERT_FALSE(s.said.empty());
  EXPECT_NE(s.said.front().find("Keep your back still"), std::string::npos) << s.said.front();
  EXPECT_EQ(s.coach.current().kind, CueKind::Moving);

  // A limb that is not off is not told, however it moves: the grading decides what is off.
  Session fine;
  fine.coach.setRoutine(fine.steps, 3000, {}, &m);
  rock(fine, {Joint::Spine, Joint::ShoulderCenter, Joint::Head}, Joint::HipCenter, 30, 150);
  EXPECT_FALSE(saidAny(fine.said, "still"));

  // The hips turning while the expert's are still: "Keep your hips still".
  Session hips;
  hips.coach.setRoutine(hips.steps, 3000, {}, &m);
  hips.live[limbOf(Joint::HipLeft)] = 0.1f;
  for (int k = 0; k < 90; ++k) {
    hips.user = hips.expert;
    const float a = 0.5f * std::sin(2 * kPi * static_cast<float>(k) / 20);
    const Eigen::AngleAxisf turn(a, Vec3::UnitY());
    for (Joint j : {Joint::HipLeft, Joint::HipRight}) hips.user[index(j)] = turn * hips.user[index(j)];
    hips.frames(1);
  }
  ASSERT_FALSE(hips.said.empty());
  EXPECT_EQ(hips.said.front().substr(hips.said.front().find(": ") + 2), "Keep your hips still");
}

TEST(Coach, SaysNothingOfALimbThatMovesAsTheExpertsDoesOrBarely) {
  // The expert moves its back in this step: the person's moving back is no error.
  const RoutineMotion moving = motionOf(3000, 3000, 3000, 0);
  Session s;
  s.coach.setRoutine(s.steps, 3000, {}, &moving);
  s.live[limbOf(Joint::Spine)] = 0.1f;
  rock(s, {Joint::Spine, Joint::ShoulderCenter, Joint::Head}, Joint::HipCenter, 20, 150);
  EXPECT_FALSE(saidAny(s.said, "still"));
  // Held still by the expert, and the person sways a few degrees: nothing either.
  const RoutineMotion still = motionOf(3000, 3000, 3000, (1u << kLimbCount) - 1);
  Session sway;
  sway.coach.setRoutine(sway.steps, 3000, {}, &still);
  sway.live[limbOf(Joint::Spine)] = 0.1f;
  rock(sway, {Joint::Spine, Joint::ShoulderCenter, Joint::Head}, Joint::HipCenter, 5, 150);
  EXPECT_FALSE(saidAny(sway.said, "still"));
}

TEST(RoutineMotion, FindsTheExpertsHoldsAndStillLimbs) {
  // An expert who raises the right arm over frames 0-59 and holds it over 60-149.
  std::vector<Skeleton> frames(150, standing());
  std::vector<RoutineStep> steps{{0, 59, "raise"}, {60, 149, "hold"}};
  for (std::size_t k = 0; k < frames.size(); ++k) {
    frames[k].timestampUs = static_cast<std::int64_t>(k) * 33'333;
    const float degrees = 90.0f * static_cast<float>(std::min<std::size_t>(k, 59)) / 59.0f;
    pitch(frames[k], {Joint::ElbowRight, Joint::WristRight, Joint::HandRight},
          Joint::ShoulderRight, degrees);
  }
  const RoutineMotion m = routineMotion(frames, steps);
  EXPECT_TRUE(m.movesThroughout(5, 50));
  EXPECT_FALSE(m.movesThroughout(70, 140));
  EXPECT_FALSE(m.movesThroughout(40, 100)) << "a window across the hold's start";
  const std::size_t upperArm = limbOf(Joint::ElbowRight);
  EXPECT_FALSE(m.stillAt(30, upperArm));
  EXPECT_TRUE(m.stillAt(100, upperArm));
  EXPECT_TRUE(m.stillAt(30, limbOf(Joint::ElbowLeft)));
}

TEST(Coach, AllocatesNothingPerFrame) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  Session s;
  s.withSteps({{0, 59, "one"}, {60, 299, "two"}});
  s.swingRightArm(0.1f);
  s.said.reserve(64);
  test::AllocationCounter counter;
  for (int k = 0; k < 300; ++k) {
    s.nowUs += 33'333;
    (void)s.coach.update({s.user, s.expert, s.live, ++s.match, s.nowUs});
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_FALSE(s.coach.current().empty());
}

// ---- score ----------------------------------------------------------------------------------

TEST(SessionScore, MapsTheCostAgainstTheRoutinesStillCost) {
  const float still = 2.0f;
  EXPECT_EQ(sessionScore(0, still), 100);
  EXPECT_EQ(sessionScore(kHalfScoreShare * still, still), 50);
  int last = 101;
  for (float c = 0; c < 3; c += 0.05f) {
    const int s = sessionScore(c, still);
    EXPECT_LE(s, last);
    last = s;
  }
  EXPECT_EQ(sessionScore(0.7f * kHalfScoreShare * still, still), 85);
  EXPECT_EQ(sessionScore(still, still), 0);  // standing still
  EXPECT_EQ(sessionScore(NAN, still), 0);
  EXPECT_EQ(sessionScore(0.1f, 0), 0);
  EXPECT_EQ(scoreWord(85), "Excellent");
  EXPECT_EQ(scoreWord(84), "Good");
  EXPECT_EQ(scoreWord(60), "Good");
  EXPECT_EQ(scoreWord(59), "Keep practising");
}

TEST(SessionScore, TheExpertsSecondTakeScoresAboutAHundredAndStandingStillLittle) {
  const auto take1 = test::perform(test::marching, 150);
  const auto take2 = test::perform(test::marching, 160, 1.72f);
  auto frame = bodyFrameOfRecording(take1);
  ASSERT_TRUE(frame);
  std::vector<Skeleton> routine(take1.size());
  for (std::size_t k = 0; k < take1.size(); ++k) toBodyFrame(take1[k], *frame, routine[k]);
  auto still = stillCost(routine, defaultSensitivity());
  ASSERT_TRUE(still) << still.error().message;
  EXPECT_GT(*still, 0.0f);
  auto second = gradeRecording(take1, take2);
  ASSERT_TRUE(second);
  EXPECT_GE(sessionScore(second->sessionCost, *still), 95) << second->sessionCost << " " << *still;
}

TEST(SessionScore, TheExpertsTakesOnlyWidenTheYardstick) {
  const float still = 2.0f;
  EXPECT_EQ(yardstickOf(still, 0), still);  // one take
  // Takes that repeat the movement closely leave C_still as it was.
  EXPECT_EQ(yardstickOf(still, 0.5f * kSpreadShare * kHalfScoreShare * still), still);
  // Takes that differ widen it to the geometric mean of the two yardsticks.
  const float spread = 4.0f * kSpreadShare * kHalfScoreShare * still;
  EXPECT_NEAR(yardstickOf(still, spread), std::sqrt(still * 4.0f * still), 1e-5f);
  // A session as far from the routine as the expert's farthest take scores higher than it would
  // against C_still alone, and still lower than a session as close as the takes' own noise.
  const int wide = sessionScore(spread, yardstickOf(still, spread));
  EXPECT_GT(wide, sessionScore(spread, still));
  EXPECT_LT(wide, sessionScore(0.25f * spread, yardstickOf(still, spread)));
}

TEST(SessionScore, TheTakesSpreadIsTheFarthestTakeAgainstTheOthers) {
  // Two takes that march alike and one whose knees come up half as high.
  const auto low = [](float t) {
    test::PoseAngles a = test::marching(t);
    a.leftHip *= 0.5f;
    a.rightHip *= 0.5f;
    a.leftKnee *= 0.5f;
    a.rightKnee *= 0.5f;
    return a;
  };
  const std::vector<std::vector<Skeleton>> alike = {test::perform(test::marching, 150),
                                                    test::perform(test::marching, 160, 1.72f)};
  std::vector<std::vector<Skeleton>> three = alike;
  three.push_back(test::perform(low, 150));
  auto near = takeSpread(alike, defaultSensitivity());
  auto far = takeSpread(three, defaultSensitivity());
  ASSERT_TRUE(near && far);
  auto lowAgainstAlike = gradeAgainstTakes(alike, three[2]);
  ASSERT_TRUE(lowAgainstAlike);
  EXPECT_FLOAT_EQ(*far, lowAgainstAlike->sessionCost);  // the farthest take: the low one
  EXPECT_LT(*near, 0.2f * *far);
  EXPECT_FALSE(takeSpread(std::span(alike).first(1), defaultSensitivity()));
  // The routine's yardstick: C_still for the alike takes, wider with the low take among them.
  auto still = stillCost(alike.front(), defaultSensitivity());
  auto alikeYardstick = scoreYardstick(alike, defaultSensitivity());
  auto threeYardstick = scoreYardstick(three, defaultSensitivity());
  ASSERT_TRUE(still && alikeYardstick && threeYardstick);
  EXPECT_EQ(*alikeYardstick, *still);
  EXPECT_GT(*threeYardstick, *still);
}

// A tracker's error that lies in the arms (marching at depth: the upper arms and the pelvis)
// hides a mistake of the thighs in the sum; above the floor, joint by joint, it shows.
TEST(SessionScore, AboveTheTrackersFloorAMistakeShowsWhereTheSumHidesIt) {
  const float still = 4.0f;  // c50 0.58
  constexpr std::size_t kArmL = index(Joint::ElbowLeft), kArmR = index(Joint::ElbowRight);
  constexpr std::size_t kThighL = index(Joint::KneeLeft), kThighR = index(Joint::KneeRight);
  JointCosts floor{};
  floor[kArmL] = floor[kArmR] = 0.9f;
  JointCosts correct = floor;  // the tracker's floor, a little noise on it
  correct[kArmL] += 0.01f;
  correct[kArmR] -= 0.1f;
  correct[kThighL] = 0.05f;
  JointCosts mistaken = floor;
  mistaken[kThighL] = mistaken[kThighR] = 0.4f;
  // The session costs alone: both far beyond c50.
  EXPECT_EQ(sessionScore(sessionCost(correct), still), 0);
  EXPECT_EQ(sessionScore(sessionCost(mistaken), still), 0);
  // In quadrature: the left arm's sqrt(0.91^2 - 0.9^2) and the thigh's 0.05.
  EXPECT_NEAR(costAboveFloor(correct, floor), std::sqrt(0.91f * 0.91f - 0.81f) + 0.05f, 1e-5f);
  EXPECT_NEAR(costAboveFloor(mistaken, floor), 0.8f, 1e-5f);
  // A mistake in a joint the tracker also errs in keeps its own size: 0.5 on a floor of 0.3
  // reads 0.5 from 0.58, not 0.28.
  JointCosts both{};
  both[kThighL] = std::sqrt(0.5f * 0.5f + 0.3f * 0.3f);
  JointCosts thighFloor{};
  thighFloor[kThighL] = 0.3f;
  EXPECT_NEAR(costAboveFloor(both, thighFloor), 0.5f, 1e-5f);
  EXPECT_GE(sessionScore(costAboveFloor(correct, floor), still), 99);
  EXPECT_LT(sessionScore(costAboveFloor(mistaken, floor), still), 60);
  // Without a floor (a session from skeletons) it is the session cost.
  EXPECT_FLOAT_EQ(costAboveFloor(mistaken, JointCosts{}), sessionCost(mistaken));
  // The pelvis is graded once and shown on both hips: counted once, as the session cost does.
  JointCosts pelvis{};
  pelvis[index(Joint::HipLeft)] = pelvis[index(Joint::HipRight)] = 0.3f;
  EXPECT_FLOAT_EQ(costAboveFloor(pelvis, JointCosts{}), 0.3f);
  JointCosts unknown = correct;
  unknown[kThighR] = NAN;
  EXPECT_EQ(sessionScore(costAboveFloor(unknown, floor), still), 0);
}

TEST(SessionScore, TheFloorFollowsTheSessionsSource) {
  Routine r;
  r.frames = test::perform(test::marching, 150);
  // From skeletons: the noiseless floor, whatever the routine carries.
  r.trackerFloor = JointCosts{};
  (*r.trackerFloor)[index(Joint::ElbowLeft)] = 0.4f;
  auto skeletons = scoreFloor(r, SessionSource::Skeletons);
  ASSERT_TRUE(skeletons);
  EXPECT_EQ(*skeletons, JointCosts{});
  // Through the tracker: the floor the routine carries.
  auto tracked = scoreFloor(r, SessionSource::Tracker);
  ASSERT_TRUE(tracked);
  EXPECT_EQ(*tracked, *r.trackerFloor);
  // A routine without one (recorded through the box): its takes' floor, zero for one take.
  r.trackerFloor.reset();
  tracked = scoreFloor(r, SessionSource::Tracker);
  ASSERT_TRUE(tracked);
  EXPECT_EQ(*tracked, JointCosts{});
  r.moreTakes = {test::perform(test::marching, 160, 1.72f), test::perform(test::marching, 140, 1.68f)};
  tracked = scoreFloor(r, SessionSource::Tracker);
  auto fromTakes = takeFloor(std::vector<std::vector<Skeleton>>{r.frames, r.moreTakes[0], r.moreTakes[1]},
                             r.nu);
  ASSERT_TRUE(tracked && fromTakes);
  EXPECT_EQ(*tracked, *fromTakes);
  EXPECT_GT(sessionCost(*tracked), 0.0f);
}

TEST(SessionScore, TheTakesFloorIsTheirMeanCostAgainstEachOtherPerJoint) {
  const std::vector<std::vector<Skeleton>> takes = {test::perform(test::marching, 150),
                                                    test::perform(test::marching, 160, 1.72f)};
  auto floor = takeFloor(takes, defaultSensitivity());
  ASSERT_TRUE(floor);
  GradingOptions o;
  o.window = kSpreadWindow;
  auto first = gradeAgainstTakes(std::span(takes).subspan(1, 1), takes[0], o);
  auto second = gradeAgainstTakes(std::span(takes).first(1), takes[1], o);
  ASSERT_TRUE(first && second);
  for (std::size_t j = 0; j < kJointCount; ++j)
    EXPECT_NEAR((*floor)[j], 0.5f * (first->rankingCosts[j] + second->rankingCosts[j]), 1e-6f) << j;
  auto one = takeFloor(std::span(takes).first(1), defaultSensitivity());
  ASSERT_TRUE(one);
  EXPECT_EQ(*one, JointCosts{});
}

// ---- the routine file -----------------------------------------------------------------------

Routine sampleRoutine() {
  Routine r;
  r.id = "march";
  r.name = "March";
  r.author = "Tandem test";
  r.recorded = "2026-12-15";
  const auto sensor = test::perform(test::marching, 60);
  auto frame = bodyFrameOfRecording(sensor);
  EXPECT_TRUE(frame);
  r.frames.resize(sensor.size());
  for (std::size_t k = 0; k < sensor.size(); ++k) toBodyFrame(sensor[k], *frame, r.frames[k]);
  return r;
}

std::string text(const std::vector<std::byte>& b) {
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

TEST(RoutineCues, RoundTripInFormatTwoAndAFileWithoutThemStaysFormatOne) {
  Routine r = sampleRoutine();
  const std::string plain = text(encodeRoutine(r, io::sha256Hex));
  EXPECT_TRUE(plain.starts_with("tandem-routine 1\n")) << "old readers still read it";
  const std::string oldHash = contentHash(r, io::sha256Hex);
  auto old = decodeRoutine(encodeRoutine(r, io::sha256Hex), io::sha256Hex);
  ASSERT_TRUE(old) << old.error().message;
  EXPECT_EQ(old->formatVersion, 1u);
  EXPECT_TRUE(old->cues.empty());

  r.cues = {{limbOf(Joint::KneeLeft), CueKind::Low, "Knee up to hip height"},
            {limbOf(Joint::KneeRight), CueKind::Low, "Right knee up to hip height"}};
  ASSERT_TRUE(validateRoutine(r)) << validateRoutine(r).error().message;
  const auto file = encodeRoutine(r, io::sha256Hex);
  EXPECT_TRUE(text(file).starts_with("tandem-routine 2\n"));
  EXPECT_NE(text(file).find("\ncue: left-thigh low Knee up to hip height\n"), std::string::npos);
  auto back = decodeRoutine(file, io::sha256Hex);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->formatVersion, 2u);
  EXPECT_EQ(back->cues, r.cues);
  EXPECT_NE(contentHash(r, io::sha256Hex), oldHash);
  r.cues.clear();
  EXPECT_EQ(contentHash(r, io::sha256Hex), oldHash) << "without cues the content hash is the format-1 one";
}

TEST(RoutineCues, RefusesBadCues) {
  Routine r = sampleRoutine();
  r.cues = {{kLimbCount, CueKind::Low, "x"}};
  EXPECT_FALSE(validateRoutine(r));
  r.cues = {{3, CueKind::Praise, "x"}};
  EXPECT_FALSE(validateRoutine(r));
  r.cues = {{3, CueKind::Low, ""}};
  EXPECT_FALSE(validateRoutine(r));
  r.cues = {{3, CueKind::Low, std::string(kMaxRoutineCueLength + 1, 'a')}};
  EXPECT_FALSE(validateRoutine(r));
  r.cues = {{3, CueKind::Low, "a"}, {3, CueKind::Low, "b"}};
  EXPECT_FALSE(validateRoutine(r));
  // A cue line in a format-1 file is not a line format 1 has.
  r.cues = {{12, CueKind::Low, "Knee up"}};
  std::string two = text(encodeRoutine(r, io::sha256Hex));
  two.replace(0, 16, "tandem-routine 1");
  auto refused = decodeRoutine(std::as_bytes(std::span(two.data(), two.size())), io::sha256Hex);
  EXPECT_FALSE(refused);
}

}  // namespace
}  // namespace tandem::coaching
