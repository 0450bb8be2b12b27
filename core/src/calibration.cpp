#include "core/calibration.hpp"

#include "core/base/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/SVD>

namespace tandem {

RigidTransform kabsch(std::span<const Vec3> from, std::span<const Vec3> to) {
  // Centroids, cross-covariance H = sum (a - a_bar)(b - b_bar)^T, H = U S V^T,
  // R = V diag(1, 1, det(V U^T)) U^T (the sign fixes a reflection), t = b_bar - R a_bar.
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < from.size(); ++k) {
    ca += from[k].cast<double>();
    cb += to[k].cast<double>();
  }
  ca /= static_cast<double>(from.size());
  cb /= static_cast<double>(to.size());
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < from.size(); ++k) {
    h += (from[k].cast<double>() - ca) * (to[k].cast<double>() - cb).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d u = svd.matrixU();
  const Eigen::Matrix3d v = svd.matrixV();
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (v * u.transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d r = v * d * u.transpose();
  RigidTransform t;
  t.rotation = r.cast<float>();
  t.translation = (cb - r * ca).cast<float>();
  return t;
}

namespace {

// The second singular value of the centred points: how far they are from lying on a line (m).
float secondSpread(std::span<const Vec3> p) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Vec3& q : p) c += q.cast<double>();
  c /= static_cast<double>(p.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& q : p) cov += (q.cast<double>() - c) * (q.cast<double>() - c).transpose();
  cov /= static_cast<double>(p.size());
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov);
  return static_cast<float>(std::sqrt(svd.singularValues()(1)));
}

}  // namespace

Result<RigidFit> fitRigidTransform(std::span<const Vec3> from, std::span<const Vec3> to,
                                   const RigidFitOptions& o) {
  if (from.size() != to.size()) return fail(ErrorCode::InvalidArgument, "point counts differ");
  const std::size_t n = from.size();
  if (n < std::max<std::size_t>(o.minPairs, 3)) {
    return fail(ErrorCode::Refused, "too few joint pairs tracked by both sensors (" +
                                        std::to_string(n) + ", need " +
                                        std::to_string(o.minPairs) + ")");
  }
  if (secondSpread(from) < o.minSpreadM || secondSpread(to) < o.minSpreadM) {
    return fail(ErrorCode::Refused,
                "the tracked joints lie (nearly) on a line: the geometry cannot fix a rotation");
  }

  const float thr2 = o.inlierThresholdM * o.inlierThresholdM;
  auto inliersOf = [&](const RigidTransform& t, std::vector<std::size_t>& out) {
    out.clear();
    for (std::size_t k = 0; k < n; ++k) {
      if ((t.apply(from[k]) - to[k]).squaredNorm() <= thr2) out.push_back(k);
    }
  };

  // RANSAC over minimal samples of three pairs, deterministic from the seed.
  std::mt19937 rng(o.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<std::size_t> best, current;
  for (int it = 0; it < o.ransacIterations; ++it) {
    const std::size_t a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    const Vec3 fa[3] = {from[a], from[b], from[c]};
    const Vec3 ta[3] = {to[a], to[b], to[c]};
    // A sample must span a triangle to define a rotation.
    if ((fa[1] - fa[0]).cross(fa[2] - fa[0]).norm() < 1e-3f) continue;
    inliersOf(kabsch(fa, ta), current);
    if (current.size() > best.size()) best.swap(current);
    if (best.size() == n) break;
  }
  if (best.size() < 3) inliersOf(kabsch(from, to), best);

  // Refit on the inliers until the set settles.
  RigidTransform t;
  std::vector<Vec3> fi, ti;
  for (int round = 0; round < 5; ++round) {
    fi.clear();
    ti.clear();
    for (std::size_t k : best) {
      fi.push_back(from[k]);
      ti.push_back(to[k]);
    }
    if (fi.size() < 3) break;
    t = kabsch(fi, ti);
    inliersOf(t, current);
    if (current == best) break;
    best.swap(current);
  }

  RigidFit fit;
  fit.transform = t;
  fit.pairs = n;
  fit.inliers = best.size();
  double sum = 0;
  for (std::size_t k : best) sum += (t.apply(from[k]) - to[k]).squaredNorm();
  fit.residualRmsM = best.empty() ? INFINITY : static_cast<float>(std::sqrt(sum / double(best.size())));

  if (static_cast<float>(best.size()) < o.minInlierFraction * static_cast<float>(n)) {
    return fail(ErrorCode::Refused, "the sensors disagree on most joints (" +
                                        std::to_string(best.size()) + " of " + std::to_string(n) +
                                        " pairs fit): is one sensor tracking someone else?");
  }
  if (fit.residualRmsM > o.maxResidualRmsM) {
    return fail(ErrorCode::Refused, "the fit is too loose: residual " +
                                        std::to_string(int(std::lround(fit.residualRmsM * 1000))) +
                                        " mm RMS");
  }
  return fit;
}

Calibrator::Calibrator(std::size_t sensorCount, std::size_t maxFrames)
    : sensorCount_(std::clamp<std::size_t>(sensorCount, 1, kMaxSensors)), maxFrames_(maxFrames) {
  frames_.reserve(sensorCount_ * maxFrames_);
}

void Calibrator::add(std::span<const Skeleton> perSensor) {
  if (perSensor.size() != sensorCount_ || frames() >= maxFrames_) return;
  frames_.insert(frames_.end(), perSensor.begin(), perSensor.end());
}

Result<Calibration> Calibrator::solve(const CalibrationOptions& o, std::optional<Vec3> up) const {
  const std::size_t nFrames = frames();
  auto at = [&](std::size_t frame, std::size_t sensor) -> const Skeleton& {
    return frames_[frame * sensorCount_ + sensor];
  };
  Calibration cal;
  cal.sensorCount = sensorCount_;

  for (std::size_t s = 0; s < sensorCount_; ++s) {
    std::size_t seeing = 0;
    for (std::size_t f = 0; f < nFrames; ++f) seeing += at(f, s).anyTracked() ? 1 : 0;
    if (seeing < o.minFramesPerSensor) {
      return fail(ErrorCode::Refused, "sensor " + std::to_string(s + 1) +
                                          " does not see the user (tracked in " +
                                          std::to_string(seeing) + " of " +
                                          std::to_string(nFrames) + " frames)");
    }
  }

  for (std::size_t s = 1; s < sensorCount_; ++s) {
    std::vector<Vec3> from, to;
    for (std::size_t f = 0; f < nFrames; ++f) {
      for (std::size_t j = 0; j < kJointCount; ++j) {
        if (at(f, 0).state[j] == TrackingState::Tracked &&
            at(f, s).state[j] == TrackingState::Tracked) {
          from.push_back(at(f, s)[j]);
          to.push_back(at(f, 0)[j]);
        }
      }
    }
    auto fit = fitRigidTransform(from, to, o.fit);
    if (!fit) {
      return fail(fit.error().code, "sensor " + std::to_string(s + 1) + ": " + fit.error().message);
    }
    cal.sensorToMain[s] = fit->transform;
    cal.residualMm[s] = fit->residualRmsM * 1000.0f;
    cal.pairs[s] = fit->pairs;
  }

  // The averaged skeleton of each frame in the main frame: per joint, the mean over the sensors
  // that tracked it (else over all), then robust averages over the window.
  std::vector<Skeleton> fused(nFrames);
  for (std::size_t f = 0; f < nFrames; ++f) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      Vec3 sum = Vec3::Zero(), sumAll = Vec3::Zero();
      int tracked = 0;
      for (std::size_t s = 0; s < sensorCount_; ++s) {
        const Vec3 p = cal.sensorToMain[s].apply(at(f, s)[j]);
        sumAll += p;
        if (at(f, s).state[j] == TrackingState::Tracked) {
          sum += p;
          ++tracked;
        }
      }
      fused[f].position[j] = tracked ? Vec3(sum / float(tracked)) : Vec3(sumAll / float(sensorCount_));
      fused[f].state[j] = tracked ? TrackingState::Tracked : TrackingState::Inferred;
    }
  }

  std::vector<float> lengths(nFrames);
  for (std::size_t j = 1; j < kJointCount; ++j) {
    const auto p = static_cast<std::size_t>(parentOf(j));
    for (std::size_t f = 0; f < nFrames; ++f) lengths[f] = (fused[f][j] - fused[f][p]).norm();
    cal.limbLengths[j] = median(lengths);
    if (!(cal.limbLengths[j] >= o.minLimbLengthM && cal.limbLengths[j] <= o.maxLimbLengthM)) {
      return fail(ErrorCode::Refused, "implausible length of the " +
                                          std::string(limbName(j - 1)) + ": " +
                                          std::to_string(int(cal.limbLengths[j] * 1000)) + " mm");
    }
  }

  auto frame = bodyFrameFrom(medianSkeleton(fused), up);
  if (!frame) return std::unexpected(frame.error());
  cal.bodyFrame = *frame;
  return cal;
}

}  // namespace tandem
