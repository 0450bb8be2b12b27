#include "core/body_frame.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/base/statistics.hpp"

namespace tandem {
namespace {

Result<BodyFrame> frameFromAxes(Vec3 across, Vec3 y, const Vec3& origin) {
  if (across.norm() < 0.05f) {
    return fail(ErrorCode::Refused,
                "the hips are not apart: no body frame (is the person in view?)");
  }
  const Vec3 x = across.normalized();
  y -= y.dot(x) * x;  // orthogonal to the body's width
  if (y.norm() < 1e-3f) {
    return fail(ErrorCode::Refused, "the up direction lies along the hips: no body frame");
  }
  y.normalize();
  const Vec3 z = x.cross(y);
  BodyFrame f;
  f.rotation.row(0) = x.transpose();
  f.rotation.row(1) = y.transpose();
  f.rotation.row(2) = z.transpose();
  f.origin = origin;
  return f;
}

bool tracked(const Skeleton& s, Joint j) {
  return s.state[index(j)] == TrackingState::Tracked;
}

// The body's line needs both feet on the floor: the ankles Tracked and level along the line
// (within kFeetLevelM). A raised foot (a leg raise, a step) in the pose lifts the mid-ankles
// forward and tilts the line by tens of degrees; the spine then gives up.
bool feetLevel(const Skeleton& s) {
  if (!tracked(s, Joint::AnkleLeft) || !tracked(s, Joint::AnkleRight) ||
      !tracked(s, Joint::ShoulderCenter)) {
    return false;
  }
  const Vec3 l = s[index(Joint::AnkleLeft)], r = s[index(Joint::AnkleRight)];
  const Vec3 line = s[index(Joint::ShoulderCenter)] - 0.5f * (l + r);
  return line.norm() > 0.1f && std::fabs((l - r).dot(line.normalized())) < kFeetLevelM;
}

}  // namespace

Result<BodyFrame> paperBodyFrameFrom(const Skeleton& s, std::optional<Vec3> up) {
  const Vec3 hips = s[index(Joint::HipRight)] - s[index(Joint::HipLeft)];
  const Vec3 y = up ? *up : Vec3(s[index(Joint::ShoulderCenter)] - s[index(Joint::HipCenter)]);
  return frameFromAxes(hips, y, s[index(Joint::HipCenter)]);
}

Result<BodyFrame> bodyFrameFrom(const Skeleton& s, std::optional<Vec3> up) {
  const Vec3 hips = s[index(Joint::HipRight)] - s[index(Joint::HipLeft)];
  if (hips.norm() < 0.05f) return frameFromAxes(hips, Vec3::UnitY(), Vec3::Zero());
  Vec3 across = hips.normalized();
  if (tracked(s, Joint::ShoulderLeft) && tracked(s, Joint::ShoulderRight)) {
    const Vec3 shoulders = s[index(Joint::ShoulderRight)] - s[index(Joint::ShoulderLeft)];
    if (shoulders.norm() > 0.05f && shoulders.normalized().dot(across) > 0.5f) {
      across += shoulders.normalized();
    }
  }
  Vec3 y;
  if (up) {
    y = *up;
  } else if (feetLevel(s)) {
    y = s[index(Joint::ShoulderCenter)] -
        0.5f * (s[index(Joint::AnkleLeft)] + s[index(Joint::AnkleRight)]);
  } else {
    y = s[index(Joint::ShoulderCenter)] - s[index(Joint::HipCenter)];
  }
  return frameFromAxes(across, y, s[index(Joint::HipCenter)]);
}

Skeleton medianSkeleton(std::span<const Skeleton> frames) {
  Skeleton out;
  if (frames.empty()) return out;
  std::vector<float> values(frames.size());
  for (std::size_t j = 0; j < kJointCount; ++j) {
    for (int c = 0; c < 3; ++c) {
      for (std::size_t k = 0; k < frames.size(); ++k) values[k] = frames[k][j][c];
      out.position[j][c] = median(values);
    }
    const auto n = std::ranges::count_if(
        frames, [j](const Skeleton& f) { return f.state[j] == TrackingState::Tracked; });
    out.state[j] = 2 * static_cast<std::size_t>(n) > frames.size() ? TrackingState::Tracked
                                                                   : TrackingState::Inferred;
  }
  out.timestampUs = frames.front().timestampUs;
  return out;
}

Skeleton trackedMedianSkeleton(std::span<const Skeleton> frames) {
  Skeleton out = medianSkeleton(frames);
  std::vector<float> values;
  values.reserve(frames.size());
  for (std::size_t j = 0; j < kJointCount; ++j) {
    for (int c = 0; c < 3; ++c) {
      values.clear();
      for (const Skeleton& f : frames) {
        if (f.state[j] == TrackingState::Tracked) values.push_back(f[j][c]);
      }
      if (!values.empty()) out.position[j][c] = median(values);
    }
    const bool any = std::ranges::any_of(
        frames, [j](const Skeleton& f) { return f.state[j] == TrackingState::Tracked; });
    out.state[j] = any ? TrackingState::Tracked : TrackingState::Inferred;
  }
  return out;
}

FrameRange stillestFrames(std::span<const Skeleton> frames, std::size_t length) {
  if (frames.size() <= length) return {0, frames.size()};
  // Per start frame (every 3rd: the window moves little in a tenth of a second), the mean over
  // the joints Tracked throughout of their positional variance.
  // Only the first half: recordings start in the exercise's start pose, facing the sensor, and a
  // still hold later (a turned stance) would give a turned frame. Among those windows, the ones
  // that see the most joints Tracked throughout (within one), then the least motion; and of the
  // windows nearly that still (within twice the least motion: jitter and sway set a floor that
  // every hold shares), the earliest, which is the start pose.
  const std::size_t lastStart = std::max(frames.size() / 2, length) - length;
  FrameRange best{0, length};
  double bestMotion = -1;
  int mostJoints = 0;
  std::vector<double> motions((lastStart / 3) + 1, -1.0);
  for (std::size_t b = 0; b <= lastStart; b += 3) {
    int joints = 0;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      bool all = true;
      for (std::size_t k = b; k < b + length && all; ++k)
        all = frames[k].state[j] == TrackingState::Tracked;
      joints += all ? 1 : 0;
    }
    mostJoints = std::max(mostJoints, joints);
  }
  for (std::size_t b = 0; b <= lastStart; b += 3) {
    double motion = 0;
    int joints = 0;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double sq = 0;
      bool all = true;
      for (std::size_t k = b; k < b + length && all; ++k) {
        all = frames[k].state[j] == TrackingState::Tracked;
        const Eigen::Vector3d p = frames[k][j].cast<double>();
        sum += p;
        sq += p.squaredNorm();
      }
      if (!all) continue;
      const double n = static_cast<double>(length);
      motion += sq / n - (sum / n).squaredNorm();
      ++joints;
    }
    // A window that sees few joints says little about stillness.
    if (joints < 10 || joints + 1 < mostJoints) continue;
    motion /= joints;
    motions[b / 3] = motion;
    if (bestMotion < 0 || motion < bestMotion) bestMotion = motion;
  }
  for (std::size_t k = 0; k < motions.size(); ++k) {
    if (motions[k] >= 0 && motions[k] <= 2.0 * bestMotion) return {3 * k, length};
  }
  return best;
}

Result<BodyFrame> robustBodyFrameOfRecording(std::span<const Skeleton> frames,
                                             std::optional<Vec3> up) {
  if (frames.empty()) return fail(ErrorCode::BadInput, "the recording has no frames");
  const FrameRange r = stillestFrames(frames);
  return bodyFrameFrom(trackedMedianSkeleton(frames.subspan(r.begin, r.count)), up);
}

Result<BodyFrame> bodyFrameOfRecording(std::span<const Skeleton> frames,
                                       std::size_t leadingFrames) {
  if (frames.empty()) return fail(ErrorCode::BadInput, "the recording has no frames");
  return paperBodyFrameFrom(medianSkeleton(frames.first(std::min(leadingFrames, frames.size()))));
}

void toBodyFrame(const Skeleton& in, const BodyFrame& frame, Skeleton& out) noexcept {
  for (std::size_t j = 0; j < kJointCount; ++j) out.position[j] = frame.toBody(in.position[j]);
  out.state = in.state;
  out.timestampUs = in.timestampUs;
}

}  // namespace tandem
