#include "eval/movement_quality.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "core/base/statistics.hpp"

namespace tandem::eval {
namespace {

constexpr std::array<Joint, 5> kFarJoints = {Joint::Head, Joint::WristLeft, Joint::WristRight,
                                             Joint::AnkleLeft, Joint::AnkleRight};

float sampleRateHz(std::span<const Skeleton> frames) {
  if (frames.size() < 2) return 30.0f;
  const double us =
      double(frames.back().timestampUs - frames.front().timestampUs) / double(frames.size() - 1);
  return us > 1000.0 ? float(1e6 / us) : 30.0f;
}

// A second-order Butterworth low pass (bilinear transform) run forward and backward, so that it
// adds no lag, the ends padded by point reflection.
std::vector<Vec3> lowPass(const std::vector<Vec3>& x, float fs, float fc) {
  const double k = std::tan(std::numbers::pi * double(fc) / double(fs));
  const double q = std::numbers::sqrt2;
  const double norm = 1.0 / (1.0 + q * k + k * k);
  const auto b0 = float(k * k * norm), b1 = 2 * b0, b2 = b0;
  const auto a1 = float(2 * (k * k - 1) * norm), a2 = float((1 - q * k + k * k) * norm);
  const std::size_t pad = std::min<std::size_t>(x.size() - 1, 30);
  std::vector<Vec3> y;
  for (std::size_t i = pad; i > 0; --i) y.push_back(2 * x.front() - x[i]);
  y.insert(y.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) y.push_back(2 * x.back() - x[x.size() - 1 - i]);
  const auto pass = [&](std::vector<Vec3>& s) {
    Vec3 x1 = s.front(), x2 = s.front(), y1 = s.front(), y2 = s.front();
    for (Vec3& v : s) {
      const Vec3 in = v;
      v = b0 * in + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = in;
      y2 = y1;
      y1 = v;
    }
  };
  pass(y);
  std::ranges::reverse(y);
  pass(y);
  std::ranges::reverse(y);
  return {y.begin() + std::ptrdiff_t(pad), y.begin() + std::ptrdiff_t(pad + x.size())};
}

std::vector<Vec3> derivative(std::span<const Vec3> x, float fs) {
  std::vector<Vec3> d(x.size(), Vec3::Zero());
  for (std::size_t i = 1; i + 1 < x.size(); ++i) d[i] = (x[i + 1] - x[i - 1]) * (fs / 2);
  if (x.size() > 1) {
    d.front() = (x[1] - x[0]) * fs;
    d.back() = (x.back() - x[x.size() - 2]) * fs;
  }
  return d;
}

// In place, radix 2 (a.size() a power of two).
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2 * std::numbers::pi / double(len);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1);
      for (std::size_t j = 0; j < len / 2; ++j) {
        const auto u = a[i + j], v = a[i + j + len / 2] * w;
        a[i + j] = u + v;
        a[i + j + len / 2] = u - v;
        w *= step;
      }
    }
  }
}

// The median (core/base/statistics.hpp), NaN where there is nothing to take it of.
double medianOrNan(std::vector<double> v) {
  return v.empty() ? std::nan("") : median(v);
}

struct JointFigures {
  double path = 0, sparc = std::nan(""), ldlj = std::nan(""), peaks = std::nan(""), jitter = 0;
};

JointFigures figuresOf(std::span<const Skeleton> frames, Joint joint) {
  JointFigures f;
  if (frames.size() < kMinMovementFrames) return f;
  const float fs = sampleRateHz(frames);
  std::vector<Vec3> raw;
  for (const Skeleton& s : frames) raw.emplace_back(s[index(joint)] - s[index(Joint::HipCenter)]);
  const auto smooth = lowPass(raw, fs, kQualityLowPassHz);
  const auto velocity = derivative(smooth, fs);
  std::vector<float> speed;
  for (const Vec3& v : velocity) speed.push_back(v.norm());
  double jitter = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    jitter += double((raw[i] - smooth[i]).squaredNorm());
    if (i > 0) f.path += double((smooth[i] - smooth[i - 1]).norm());
  }
  f.jitter = std::sqrt(jitter / double(raw.size()));
  auto sorted = speed;
  std::ranges::sort(sorted);
  const float threshold = kMovementSpeedShare * sorted[sorted.size() * 95 / 100];
  std::vector<double> sparcs, ldljs, peaks;
  for (std::size_t begin = 0; begin < speed.size();) {
    if (speed[begin] <= threshold) {
      ++begin;
      continue;
    }
    // A pause shorter than kLongestHesitationS is a hesitation within the movement.
    const auto pauseFrames = std::size_t(kLongestHesitationS * fs);
    std::size_t end = begin;
    for (std::size_t below = 0; end < speed.size() && below <= pauseFrames; ++end)
      below = speed[end] > threshold ? 0 : below + 1;
    while (end > begin && speed[end - 1] <= threshold) --end;
    if (end - begin >= kMinMovementFrames) {
      const std::span<const float> s(speed.data() + begin, end - begin);
      sparcs.push_back(spectralArcLength(s, fs));
      ldljs.push_back(logDimensionlessJerk({velocity.data() + begin, end - begin}, fs));
      peaks.push_back(double(speedPeaks(s)));
    }
    begin = end;
  }
  f.sparc = medianOrNan(sparcs);
  f.ldlj = medianOrNan(ldljs);
  f.peaks = medianOrNan(peaks);
  return f;
}

}  // namespace

float spectralArcLength(std::span<const float> speed, float sampleHz) {
  if (speed.empty()) return 0;
  std::size_t n = 1;
  while (n < speed.size()) n <<= 1;
  n <<= 4;  // zero padding
  std::vector<std::complex<double>> a(n);
  std::ranges::copy(speed, a.begin());
  fft(a);
  const double df = double(sampleHz) / double(n);
  const std::size_t top = std::min(n / 2, std::size_t(10.0 / df));  // 10 Hz at most
  std::vector<double> magnitude(top + 1);
  for (std::size_t i = 0; i <= top; ++i) magnitude[i] = std::abs(a[i]);
  const double dc = magnitude[0];
  if (!(dc > 0)) return 0;
  for (double& m : magnitude) m /= dc;
  std::size_t cut = 0;  // the adaptive cut-off: the last frequency above the threshold
  for (std::size_t i = 0; i <= top; ++i)
    if (magnitude[i] >= 0.05) cut = i;
  if (cut == 0) return 0;
  const double fc = double(cut) * df;
  double length = 0;  // eq. 3 of the 2015 paper, the frequency axis normalised by fc
  for (std::size_t i = 1; i <= cut; ++i)
    length += std::hypot(df / fc, magnitude[i] - magnitude[i - 1]);
  return float(-length);
}

float logDimensionlessJerk(std::span<const Vec3> velocity, float sampleHz) {
  if (velocity.size() < 3) return 0;
  const auto acceleration = derivative(velocity, sampleHz);
  const auto jerk = derivative(acceleration, sampleHz);
  double integral = 0, peak = 0;
  for (std::size_t i = 0; i < velocity.size(); ++i) {
    integral += double(jerk[i].squaredNorm()) / double(sampleHz);
    peak = std::max(peak, double(velocity[i].squaredNorm()));
  }
  if (!(peak > 0) || !(integral > 0)) return 0;
  const double t = double(velocity.size()) / double(sampleHz);
  return float(-std::log(t * t * t / peak * integral));
}

std::size_t speedPeaks(std::span<const float> v) {
  if (v.size() < 3) return 0;
  const float vmax = *std::ranges::max_element(v);
  std::size_t peaks = 0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    if (!(v[i] > v[i - 1] && v[i] >= v[i + 1])) continue;
    float leftMin = v[i], rightMin = v[i];  // the lowest speed before a higher one, each side
    for (std::size_t j = i; j-- > 0 && v[j] <= v[i];) leftMin = std::min(leftMin, v[j]);
    for (std::size_t j = i + 1; j < v.size() && v[j] <= v[i]; ++j)
      rightMin = std::min(rightMin, v[j]);
    if (v[i] - std::max(leftMin, rightMin) >= 0.1f * vmax) ++peaks;
  }
  return peaks;
}

MovementQuality qualityAgainstExpert(std::span<const Skeleton> expert,
                                     std::span<const Skeleton> user) {
  std::array<JointFigures, kFarJoints.size()> e{}, u{};
  double longest = 0;
  for (std::size_t j = 0; j < kFarJoints.size(); ++j) {
    e[j] = figuresOf(expert, kFarJoints[j]);
    u[j] = figuresOf(user, kFarJoints[j]);
    longest = std::max(longest, e[j].path);
  }
  double sparc = 0, ldlj = 0, peaks = 0, jitter = 0;
  int moved = 0, still = 0;
  for (std::size_t j = 0; j < kFarJoints.size(); ++j) {
    if (e[j].path >= 0.5 * longest) {
      const double s = std::log(u[j].sparc / e[j].sparc);
      if (!std::isfinite(s)) continue;  // no movement found in one of them
      ++moved;
      sparc += s;
      ldlj += e[j].ldlj - u[j].ldlj;
      peaks += std::log(std::max(u[j].peaks, 1.0) / std::max(e[j].peaks, 1.0));
    } else if (e[j].jitter > 0 && u[j].jitter > 0) {
      ++still;
      jitter += std::log(u[j].jitter / e[j].jitter);
    }
  }
  const float none = std::nanf("");
  MovementQuality q;
  q.sparc = moved ? float(sparc / moved) : none;
  q.ldlj = moved ? float(ldlj / moved) : none;
  q.peaks = moved ? float(peaks / moved) : none;
  q.stillJitter = still ? float(jitter / still) : none;
  return q;
}

}  // namespace tandem::eval
