// The person's torso width and arm length (limb_lengths.hpp).

#include "core/tracking/limb_lengths.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "body_tracker_parts.hpp"
#include "core/base/statistics.hpp"
#include "core/tracking/model_fit.hpp"

namespace tandem::tracking {

using namespace detail;

void LimbLengths::configure(const Intrinsics& in, int stride) {
  in_ = in;
  stride_ = stride;
}

void LimbLengths::reset() noexcept {
  widthSum_ = 0;
  widthFrames_ = 0;
  armSampleCount_ = 0;
  armScale_ = 1.0f;
}

void LimbLengths::measureWidth(ModelFit& fit, int frame, int widthFrames) noexcept {
  if (frame >= widthFrames) return;
  sampleWidth(fit);
  if (frame + 1 == widthFrames && widthFrames_ > 0)
    fit.model().setTorsoHalfWidth(widthSum_ / static_cast<float>(widthFrames_));
}

void LimbLengths::measureArms(ModelFit& fit, int frame, int armFrames) noexcept {
  if (frame >= armFrames) return;
  sampleArms(fit);
  if (frame + 1 != armFrames || armSampleCount_ < 5) return;
  // Robust median over the window; a measured arm beyond +-25 % of the proportional one is taken
  // as a failed measurement's bound, not as the person.
  armScale_ = std::clamp(median(std::span(armSamples_.data(), armSampleCount_)), 0.75f, 1.25f);
  BodyModel& model = fit.model();
  model.upperArm *= armScale_;
  model.forearm *= armScale_;
  model.hand *= armScale_;
}

void LimbLengths::sampleWidth(const ModelFit& fit) noexcept {
  const BodyPose& pose = fit.pose();
  const std::span<const Vec3> points = fit.points();
  const std::span<const std::int8_t> parts = fit.parts();
  // The torso's half-width: 1.7 standard deviations of its points across the spine (an evenly
  // seen width w has sd w / sqrt(12); its half-width is sqrt(3) sd), averaged over the first
  // frames.
  double s = 0, s2 = 0;
  std::size_t n = 0;
  const Vec3 c = pose.joint[idx(J::Spine)];
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (parts[i] != static_cast<std::int8_t>(Part::Torso)) continue;
    const double l = static_cast<double>((points[i] - c).dot(pose.left));
    s += l;
    s2 += l * l;
    ++n;
  }
  if (n < kMinTorsoPoints) return;
  const double mean = s / static_cast<double>(n);
  const double sd = std::sqrt(std::max(0.0, s2 / static_cast<double>(n) - mean * mean));
  widthSum_ += static_cast<float>(std::sqrt(3.0) * sd);
  ++widthFrames_;
}

bool LimbLengths::insideView(const Vec3& p) const noexcept {
  // At least two grid cells inside the image (cells at the edge may be the cut-off body).
  if (p.z() <= 0.1f) return false;
  const Intrinsics& in = in_;
  const float margin = 2.0f * static_cast<float>(stride_);
  const float u = in.fx * p.x() / p.z() + in.cx, v = in.fy * p.y() / p.z() + in.cy;
  return u >= margin && v >= margin && u < static_cast<float>(in.width) - margin &&
         v < static_cast<float>(in.height) - margin;
}

void LimbLengths::sampleArms(const ModelFit& fit) noexcept {
  const BodyModel& model = fit.model();
  const BodyPose& pose = fit.pose();
  const std::span<const Vec3> points = fit.points();
  const std::span<const std::int8_t> parts = fit.parts();
  // Each arm seen straight and whole (both segments well supported, its points close to one line
  // from the shoulder) gives one sample: the farthest of its points along that line (the
  // fingertips) from the shoulder joint, against the model's shoulder-to-fingertip length
  // (upper arm + forearm + the whole hand, Winter's 0.108 H = twice the wrist-to-palm length).
  const float modelReach = model.upperArm + model.forearm + 2.0f * model.hand;
  for (const bool left : {true, false}) {
    const Part upper = left ? Part::UpperArmL : Part::UpperArmR;
    const Part lower = left ? Part::ForearmL : Part::ForearmR;
    if (fit.support(upper) < 0.5f || fit.support(lower) < 0.5f) continue;
    const Vec3 s = pose.joint[idx(left ? J::ShoulderLeft : J::ShoulderRight)];
    // Straight by the fit too: the elbow bent under 20 degrees (a bent arm's points lie close to
    // the shoulder-to-centre line as well when the bend is in the view's plane: the "goal post").
    const Vec3 elbow = pose.joint[idx(left ? J::ElbowLeft : J::ElbowRight)];
    const Vec3 wrist = pose.joint[idx(left ? J::WristLeft : J::WristRight)];
    if ((elbow - s).normalized().dot((wrist - elbow).normalized()) < 0.94f) continue;
    // The fingertips within the view: a hand beyond the image's edge (raised overhead) is cut off,
    // and its farthest point is not the fingertips.
    if (!insideView(wrist + (wrist - elbow).normalized() * (2.0f * model.hand))) continue;
    const auto pu = static_cast<std::int8_t>(upper), pl = static_cast<std::int8_t>(lower);
    Vec3 centre = Vec3::Zero();
    std::size_t n = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (parts[i] != pu && parts[i] != pl) continue;
      centre += points[i];
      ++n;
    }
    if (n < 20) continue;
    const Vec3 u = (centre / static_cast<float>(n) - s).normalized();
    float far = 0, perpSum = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (parts[i] != pu && parts[i] != pl) continue;
      const Vec3 q = points[i] - s;
      const float t = q.dot(u);
      const float perp = (q - t * u).norm();
      perpSum += perp;
      if (perp < 2.5f * model.upperArmRadius) far = std::max(far, t);
    }
    // Straight: the points stay within about an arm's girth of the line (a bent elbow puts the
    // forearm's points well off the shoulder-to-centre line).
    if (perpSum / static_cast<float>(n) > 2.0f * model.upperArmRadius) continue;
    if (armSampleCount_ < armSamples_.size()) armSamples_[armSampleCount_++] = far / modelReach;
  }
}

}  // namespace tandem::tracking
