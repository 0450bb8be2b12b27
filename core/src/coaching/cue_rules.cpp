#include "core/coaching/cue_rules.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tandem::coaching {

namespace {

constexpr float kDegreesPerRadian = 57.29578f;

Vec3 directionOf(const Skeleton& s, std::size_t limb) noexcept {
  const Vec3 d = s[limbChild(limb)] - s[limbParent(limb)];
  const float n = d.norm();
  return n > 1e-6f ? Vec3(d / n) : Vec3::Zero();
}

float angleDegrees(const Vec3& a, const Vec3& b) noexcept {
  if (a.isZero() || b.isZero()) return 0;
  return std::acos(std::clamp(a.dot(b), -1.0f, 1.0f)) * kDegreesPerRadian;
}

// The limb above in the same arm, leg or trunk (kNoLimb at the chain's top): a coach names an
// arm by its upper arm at most, a leg by its thigh, and the collarbones and hips are not part of
// the arms' and legs' chains.
std::size_t chainParent(std::size_t limb) noexcept {
  switch (bodyPartOf(limb)) {
    case BodyPart::Forearm:
      return sideOf(limb) == Side::Left ? 4 : 8;
    case BodyPart::Shin:
      return sideOf(limb) == Side::Left ? 12 : 16;
    case BodyPart::Head:
      return 1;
    case BodyPart::Back:
      return limb == 1 ? 0 : kNoLimb;
    default:
      return kNoLimb;
  }
}

// The upper arm of the expert hangs down (within about 45 degrees of straight down).
bool hangsDown(const Skeleton& expert, std::size_t limb) noexcept {
  return directionOf(expert, limb).y() < -0.7f;
}

struct Words {
  const char* one;   // "%s" is the side ("left", "right")
  const char* both;  // the same advice for both sides
};

Words backWords(CueKind k) noexcept {
  switch (k) {
    case CueKind::Back:
    case CueKind::High:
      return {"Keep your back straight", "Keep your back straight"};
    case CueKind::Wide:
    case CueKind::Narrow:
      return {"Stand up straight, do not lean sideways", "Stand up straight, do not lean sideways"};
    case CueKind::Moving:
      return {"Keep your back still", "Keep your back still"};
    default:
      return {"Straighten your back", "Straighten your back"};
  }
}

Words headWords(CueKind k) noexcept {
  switch (k) {
    case CueKind::Back:
    case CueKind::High:
      return {"Keep your head level", "Keep your head level"};
    case CueKind::Wide:
    case CueKind::Narrow:
      return {"Keep your head straight", "Keep your head straight"};
    case CueKind::Moving:
      return {"Keep your head still", "Keep your head still"};
    default:
      return {"Keep your head up", "Keep your head up"};
  }
}

Words shoulderWords(CueKind k) noexcept {
  switch (k) {
    case CueKind::High:
      return {"Relax your %s shoulder down", "Relax your shoulders down"};
    case CueKind::Forward:
      return {"Pull your %s shoulder back", "Pull your shoulders back"};
    case CueKind::Moving:
      return {"Keep your %s shoulder still", "Keep your shoulders still"};
    default:
      return {"Keep your shoulders level", "Keep your shoulders level"};
  }
}

Words upperArmWords(CueKind k, bool hanging, bool level) noexcept {
  switch (k) {
    case CueKind::Forward:
    case CueKind::Wide:
    case CueKind::Moving:
      if (hanging) return {"Keep your %s upper arm at your side", "Keep your upper arms at your sides"};
      if (k == CueKind::Moving) return {"Keep your %s upper arm still", "Keep your upper arms still"};
      if (k == CueKind::Wide) return {"Bring your %s arm closer in", "Bring your arms closer in"};
      return {"Bring your %s arm back", "Bring your arms back"};
    case CueKind::Back:
      return {"Bring your %s arm forward", "Bring your arms forward"};
    case CueKind::Low:
      if (level) return {"Raise your %s arm to shoulder height", "Raise your arms to shoulder height"};
      return {"Raise your %s arm higher", "Raise your arms higher"};
    case CueKind::High:
      return {"Lower your %s arm", "Lower your arms"};
    default:  // Narrow
      return {"Take your %s arm out wider", "Take your arms out wider"};
  }
}

Words forearmWords(CueKind k) noexcept {
  switch (k) {
    case CueKind::Bent: return {"Straighten your %s arm", "Straighten your arms"};
    case CueKind::Straight: return {"Bend your %s elbow more", "Bend your elbows more"};
    case CueKind::Low: return {"Raise your %s hand higher", "Raise your hands higher"};
    case CueKind::High: return {"Lower your %s hand", "Lower your hands"};
    case CueKind::Forward: return {"Bring your %s hand back", "Bring your hands back"};
    case CueKind::Back: return {"Bring your %s hand forward", "Bring your hands forward"};
    case CueKind::Wide: return {"Bring your %s hand in", "Bring your hands in"};
    case CueKind::Narrow: return {"Take your %s hand out wider", "Take your hands out wider"};
    default: return {"Keep your %s forearm still", "Keep your forearms still"};
  }
}

Words thighWords(CueKind k, bool lifted, bool kneeBent) noexcept {
  switch (k) {
    case CueKind::Low: return {"Lift your %s knee higher", "Lift your knees higher"};
    case CueKind::High: return {"Lower your %s knee", "Lower your knees"};
    case CueKind::Back:
      // Behind the expert's: a knee not lifted as far, a stance not sunk as low, or (the expert
      // standing straight on the leg, as a marcher's standing leg) the knee back of the hip.
      if (lifted) return {"Lift your %s knee higher", "Lift your knees higher"};
      if (kneeBent) return {"Bend your %s knee and sink lower", "Bend your knees and sink lower"};
      return {"Keep your %s knee under your hip", "Keep your knees under your hips"};
    case CueKind::Forward:
    case CueKind::Wide:
      return {"Keep your %s knee over your foot", "Keep your knees over your feet"};
    case CueKind::Narrow: return {"Push your %s knee out", "Push your knees out"};
    default: return {"Keep your %s leg still", "Keep your legs still"};
  }
}

Words shinWords(CueKind k) noexcept {
  switch (k) {
    case CueKind::Bent: return {"Straighten your %s leg", "Straighten your legs"};
    case CueKind::Straight: return {"Bend your %s knee more", "Bend your knees more"};
    case CueKind::Narrow: return {"Step your %s foot wider", "Step your feet wider apart"};
    case CueKind::Wide: return {"Bring your %s foot closer in", "Bring your feet closer together"};
    case CueKind::Forward: return {"Keep your %s foot under your knee", "Keep your feet under your knees"};
    case CueKind::Back: return {"Bring your %s foot forward", "Bring your feet forward"};
    case CueKind::Low: return {"Lift your %s foot higher", "Lift your feet higher"};
    case CueKind::High: return {"Lower your %s foot", "Lower your feet"};
    default: return {"Keep your %s foot still", "Keep your feet still"};
  }
}

Words wordsFor(BodyPart part, CueKind k, std::size_t limb, const Skeleton& expert) noexcept {
  switch (part) {
    case BodyPart::Back: return backWords(k);
    case BodyPart::Head: return headWords(k);
    case BodyPart::Shoulder: return shoulderWords(k);
    case BodyPart::UpperArm:
      return upperArmWords(k, hangsDown(expert, limb),
                           std::abs(directionOf(expert, limb).y()) < 0.35f);
    case BodyPart::Forearm: return forearmWords(k);
    case BodyPart::Hips:
      if (k == CueKind::Moving) return {"Keep your hips still", "Keep your hips still"};
      return {"Keep your hips level and facing forward", "Keep your hips level and facing forward"};
    case BodyPart::Thigh:
      return thighWords(k, directionOf(expert, limb).y() > -0.8f,
                        angleDegrees(directionOf(expert, limb), directionOf(expert, limb + 1)) >=
                            kBendDegrees);
    case BodyPart::Shin: return shinWords(k);
  }
  return {"", ""};
}

}  // namespace

std::string_view cueKindName(CueKind k) noexcept {
  switch (k) {
    case CueKind::Low: return "low";
    case CueKind::High: return "high";
    case CueKind::Forward: return "forward";
    case CueKind::Back: return "back";
    case CueKind::Wide: return "wide";
    case CueKind::Narrow: return "narrow";
    case CueKind::Bent: return "bent";
    case CueKind::Straight: return "straight";
    case CueKind::Moving: return "moving";
    default: return "";
  }
}

CueKind cueKindByName(std::string_view name) noexcept {
  for (std::size_t k = 1; k <= static_cast<std::size_t>(CueKind::Moving); ++k) {
    const auto kind = static_cast<CueKind>(k);
    if (cueKindName(kind) == name) return kind;
  }
  return CueKind::None;
}

BodyPart bodyPartOf(std::size_t limb) noexcept {
  switch (limb) {
    case 0: case 1: return BodyPart::Back;
    case 2: return BodyPart::Head;
    case 3: case 7: return BodyPart::Shoulder;
    case 4: case 8: return BodyPart::UpperArm;
    case 5: case 6: case 9: case 10: return BodyPart::Forearm;
    case 11: case 15: return BodyPart::Hips;
    case 12: case 16: return BodyPart::Thigh;
    default: return BodyPart::Shin;  // shins and feet
  }
}

Side sideOf(std::size_t limb) noexcept {
  if (limb >= 3 && limb <= 6) return Side::Left;
  if (limb >= 7 && limb <= 10) return Side::Right;
  if (limb >= 11 && limb <= 14) return Side::Left;
  if (limb >= 15 && limb < kLimbCount) return Side::Right;
  return Side::Centre;
}

std::size_t mirrorLimb(std::size_t limb) noexcept {
  if (limb >= 3 && limb <= 6) return limb + 4;
  if (limb >= 7 && limb <= 10) return limb - 4;
  if (limb >= 11 && limb <= 14) return limb + 4;
  if (limb >= 15 && limb < kLimbCount) return limb - 4;
  return limb;
}

void limbErrors(const Skeleton& user, const Skeleton& expert, LimbErrors& out) noexcept {
  std::array<Vec3, kLimbCount> u, e;
  for (std::size_t l = 0; l < kLimbCount; ++l) {
    u[l] = directionOf(user, l);
    e[l] = directionOf(expert, l);
    out[l].offset = u[l] - e[l];
    out[l].degrees = angleDegrees(u[l], e[l]);
    out[l].bendDegrees = 0;
  }
  // Elbow and knee flexion: the angle between the limb and the one above it (0: straight). The
  // knee bends forward and back only: its flexion is measured in the side view (x left out), so
  // that feet set in under knees pushed out read as a stance, not as a bent knee.
  const auto side = [](const Vec3& v) {
    const Vec3 p(0, v.y(), v.z());
    return p.norm() > 1e-6f ? Vec3(p.normalized()) : Vec3::Zero();
  };
  for (std::size_t l : {5u, 9u}) {
    out[l].bendDegrees = angleDegrees(u[l - 1], u[l]) - angleDegrees(e[l - 1], e[l]);
  }
  for (std::size_t l : {13u, 17u}) {
    out[l].bendDegrees = angleDegrees(side(u[l - 1]), side(u[l])) -
                         angleDegrees(side(e[l - 1]), side(e[l]));
  }
}

std::size_t limbToName(const LimbErrors& errors, std::size_t worst,
                       const LimbFlags* unnamed) noexcept {
  if (worst >= kLimbCount) return kNoLimb;
  std::size_t named = worst;
  if (named == 6 || named == 10 || named == 14 || named == 18) named -= 1;  // hand, foot
  const float reference = std::max(errors[worst].degrees, errors[named].degrees);
  const float enough = std::max(kMinNamedDegrees, 0.5f * reference);
  // The head sits on the back: a neck tilted the way the upper back leans, by a visible amount, is
  // the back's fault however much further the head goes (the neck is short, and tracked from
  // depth the head's joint goes back further than the trunk leans: the press's lean at --depth
  // was told "Keep your head level"). A lean spread along the whole back counts alike: both of
  // its segments off the neck's way by half that amount each (tracked from depth the press's
  // lean reads 7-9 degrees at the lower back, 10-12 at the upper back and 33-35 at the neck,
  // where the skeletons read up to 12, 16-21 and about 20: the upper back's share of the lean
  // goes into the head's joint).
  constexpr std::size_t kNeck = 2, kUpperBack = 1, kLowerBack = 0;
  const CueKind neckKind = errorKind(kNeck, errors[kNeck]);
  const auto leansWithNeck = [&](std::size_t back, float degrees) {
    return errors[back].degrees >= degrees && errorKind(back, errors[back]) == neckKind;
  };
  if (named == kNeck && (leansWithNeck(kUpperBack, kMinNamedDegrees) ||
                         (leansWithNeck(kUpperBack, 0.5f * kMinNamedDegrees) &&
                          leansWithNeck(kLowerBack, 0.5f * kMinNamedDegrees))))
    named = kUpperBack;
  for (std::size_t p = chainParent(named); p != kNoLimb; p = chainParent(p)) {
    if (errors[p].degrees >= enough && (unnamed == nullptr || !(*unnamed)[p])) named = p;
  }
  return named;
}

std::size_t chainTop(std::size_t limb) noexcept {
  if (limb >= kLimbCount) return kNoLimb;
  for (std::size_t p = chainParent(limb); p != kNoLimb; p = chainParent(p)) limb = p;
  return limb;
}

bool chainAbove(std::size_t upper, std::size_t lower) noexcept {
  if (lower >= kLimbCount) return false;
  for (std::size_t p = chainParent(lower); p != kNoLimb; p = chainParent(p))
    if (p == upper) return true;
  return false;
}

CueKind errorKind(std::size_t limb, const LimbError& e) noexcept {
  const BodyPart part = bodyPartOf(limb);
  if ((part == BodyPart::Forearm || part == BodyPart::Shin) &&
      std::abs(e.bendDegrees) >= kBendDegrees && std::abs(e.bendDegrees) >= 0.6f * e.degrees)
    return e.bendDegrees > 0 ? CueKind::Bent : CueKind::Straight;
  const float up = e.offset.y();
  const float forward = -e.offset.z();
  float out = e.offset.x();  // towards the person's right
  if (sideOf(limb) == Side::Left) out = -out;
  if (sideOf(limb) == Side::Centre) out = std::abs(out);  // a lean to either side
  const float au = std::abs(up), af = std::abs(forward), ao = std::abs(out);
  if (au >= af && au >= ao) return up > 0 ? CueKind::High : CueKind::Low;
  if (af >= ao) return forward > 0 ? CueKind::Forward : CueKind::Back;
  return out > 0 ? CueKind::Wide : CueKind::Narrow;
}

LimbError toldError(const LimbErrors& errors, std::size_t named) noexcept {
  if (named >= kLimbCount) return LimbError{};
  if (bodyPartOf(named) != BodyPart::Back) return errors[named];
  constexpr std::size_t kLowerBack = 0, kUpperBack = 1;
  LimbError back = errors[named];
  back.offset = errors[kLowerBack].offset + errors[kUpperBack].offset;
  return back;
}

bool mirroredToo(const LimbErrors& errors, std::size_t limb, CueKind kind) noexcept {
  const std::size_t m = mirrorLimb(limb);
  if (m == limb || limb >= kLimbCount) return false;
  return errors[m].degrees >= kMinNamedDegrees && errorKind(m, errors[m]) == kind;
}

void wordCue(Cue& cue, const Skeleton& expert, std::span<const AuthoredCue> authored) noexcept {
  switch (cue.kind) {
    case CueKind::None: cue.words.assign(""); return;
    case CueKind::TooFast: cue.words.assign("Slow down"); return;
    case CueKind::TooSlow: cue.words.assign("Speed up a little"); return;
    case CueKind::Praise: cue.words.assign(kPraiseText); return;
    default: break;
  }
  if (cue.limb >= kLimbCount) {
    cue.words.assign("");
    return;
  }
  for (const AuthoredCue& a : authored) {
    const bool limbMatches =
        a.limb == cue.limb || (cue.bothSides && a.limb == mirrorLimb(cue.limb));
    if (limbMatches && a.kind == cue.kind && !a.text.empty()) {
      cue.words.assign(a.text);
      return;
    }
  }
  const Words w = wordsFor(bodyPartOf(cue.limb), cue.kind, cue.limb, expert);
  const Side side = sideOf(cue.limb);
  char buf[CueText::kRoom + 1];
  const char* fmt = cue.bothSides ? w.both : w.one;
  const char* sideWord = side == Side::Left ? "left" : side == Side::Right ? "right" : "";
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
  const int n = std::snprintf(buf, sizeof buf, fmt, sideWord);
#pragma GCC diagnostic pop
  cue.words.assign(std::string_view(buf, n < 0 ? 0 : std::min<std::size_t>(static_cast<std::size_t>(n), CueText::kRoom)));
}

}  // namespace tandem::coaching
