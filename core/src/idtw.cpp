#include "core/idtw.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "idtw_kernels.hpp"

namespace tandem {
namespace {
using idtw::kInf;
using idtw::kStride;
using idtw::kTotal;
using idtw::L;
using idtw::laneDistance;
using idtw::localCost;
using idtw::updateBandShared;

constexpr std::size_t kPushedStride = 4 * L;  // a pushed user frame: x, y, z, w per lane
// The replay's cell: the path's summed cost (lane kTotal of G), then per lane the sums along the
// path of moving * c, moving * w and w (w the user's confidence), then of c0 and moving * c0 (c0 the
// local cost with the noise floor alone as its dead zone, no tolerance).
constexpr std::size_t kReplayStride = 1 + 5 * L;

// On x86-64 the per-joint column update is also compiled for AVX2 and picked at load time (the
// baseline stays SSE2, so the binary runs anywhere); elsewhere (aarch64: NEON) it is compiled
// once. The same operations in the same order per lane, without fused multiply-adds (see
// core/CMakeLists.txt): the clones give identical results.
// Not under the sanitizers: their instrumented load-time resolver would run before their runtime
// is set up (ThreadSanitizer's crashes the program during relocation).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define TANDEM_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define TANDEM_VECTOR_CLONES
#endif

// PerJoint (paper eq. 5, each joint its own path): G(a, b) for `count` expert frames from the
// band's start, in place; diag, left and colMin carry G(a-1, b-1), G(a, b-1) and the column's
// minimum per lane.
TANDEM_VECTOR_CLONES
void updateBandPerJoint(const float* __restrict e, float* __restrict g, std::size_t count,
                        const float* __restrict ux, const float* __restrict uy,
                        const float* __restrict uz, float* __restrict diag, float* __restrict left,
                        float* __restrict colMin) noexcept {
  for (std::size_t b = 0; b < count; ++b, e += kStride, g += L) {
    for (std::size_t l = 0; l < L; ++l) {
      const float c = laneDistance(e, ux, uy, uz, l);
      const float up = g[l];
      const float next = c + std::min(std::min(up, diag[l]), left[l]);
      diag[l] = up;
      left[l] = next;
      g[l] = next;
      colMin[l] = std::min(colMin[l], next);
    }
  }
}

}  // namespace

Result<void> IdtwBank::configure(std::size_t capacityFrames, std::size_t window, WarpPath path,
                                 std::size_t userCapacityFrames) {
  if (capacityFrames == 0) return fail(ErrorCode::InvalidArgument, "IDTW capacity must be > 0");
  capacity_ = capacityFrames;
  window_ = window;
  path_ = path;
  expert_.assign(capacity_ * kStride, 0.0f);
  tolerance_.assign(capacity_ * L, 0.0f);
  column_.assign(capacity_ * L, kInf);
  const bool shared = path_ == WarpPath::Shared;
  userCapacity_ = shared ? (userCapacityFrames ? userCapacityFrames : 2 * capacity_) : 0;
  pushedFrames_.assign(userCapacity_ * kPushedStride, 0.0f);
  bandLoOf_.assign(userCapacity_, 0);
  replay_.assign(shared ? capacity_ * kReplayStride : 0, 0.0f);
  expertFrames_ = 0;
  tau_.fill(0.0f);
  reset();
  return {};
}

Result<void> IdtwBank::setExpert(std::span<const JointDirections> expert,
                                 std::span<const JointWeights> weights,
                                 std::span<const JointCosts> tolerance) {
  if (expert.empty()) return fail(ErrorCode::InvalidArgument, "the expert routine has no frames");
  if (expert.size() > capacity_) {
    return fail(ErrorCode::InvalidArgument, "the routine has " + std::to_string(expert.size()) +
                                                " frames; this bank holds " +
                                                std::to_string(capacity_));
  }
  if (!weights.empty() && weights.size() != expert.size()) {
    return fail(ErrorCode::InvalidArgument, "the expert's confidences do not match its frames");
  }
  if (!tolerance.empty() && tolerance.size() != expert.size()) {
    return fail(ErrorCode::InvalidArgument, "the expert's tolerances do not match its frames");
  }
  expertFrames_ = expert.size();
  std::fill_n(tolerance_.begin(), expertFrames_ * L, 0.0f);
  for (std::size_t b = 0; b < expertFrames_; ++b) {
    float* e = expert_.data() + b * kStride;
    for (std::size_t l = 0; l + 1 < L; ++l) {
      const Vec3& d = expert[b][l + 1];
      e[l] = d.x();
      e[L + l] = d.y();
      e[2 * L + l] = d.z();
      e[3 * L + l] = weights.empty() ? 1.0f : std::clamp(weights[b][l + 1], 0.0f, 1.0f);
      if (!tolerance.empty()) tolerance_[b * L + l] = std::max(0.0f, tolerance[b][l + 1]);
    }
    e[L - 1] = e[2 * L - 1] = e[3 * L - 1] = e[4 * L - 1] = 0.0f;
  }
  applyDeadZone();
  reset();
  return {};
}

void IdtwBank::setDeadZone(const JointCosts& tau) noexcept {
  for (std::size_t l = 0; l + 1 < L; ++l) tau_[l] = std::max(0.0f, tau[l + 1]);
  tau_[L - 1] = 0.0f;
  applyDeadZone();
}

void IdtwBank::applyDeadZone() noexcept {
  // Each expert frame's dead zone: the noise floor plus that frame's tolerance (O(M), at the
  // start of a session).
  for (std::size_t b = 0; b < expertFrames_; ++b) {
    float* t = expert_.data() + b * kStride + 4 * L;
    for (std::size_t l = 0; l < L; ++l) t[l] = tau_[l] + tolerance_[b * L + l];
  }
}

void IdtwBank::reset() noexcept {
  std::fill(column_.begin(), column_.end(), kInf);
  columnMin_.fill(0.0f);
  userWeight_.fill(0.0f);
  ux_.fill(0.0f);
  uy_.fill(0.0f);
  uz_.fill(0.0f);
  uw_.fill(0.0f);
  userFrames_ = 0;
  bandLo_ = bandHi_ = 0;
  centre_ = 0;
  best_ = 0;
}

void IdtwBank::push(const JointDirections& user, const JointWeights* weights) noexcept {
  const std::size_t m = expertFrames_;
  if (m == 0) return;

  // The band of expert frames this column covers.
  std::size_t lo = 0, hi = m - 1;
  const bool banded = window_ != 0 && window_ < m;
  if (banded) {
    const std::size_t behind = window_ / 4;  // the best match lags (idtw.hpp)
    lo = std::min(centre_ > behind ? centre_ - behind : 0, m - window_);
    hi = lo + window_ - 1;
  }

  const bool shared = path_ == WarpPath::Shared;
  for (std::size_t l = 0; l + 1 < L; ++l) {
    ux_[l] = user[l + 1].x();
    uy_[l] = user[l + 1].y();
    uz_[l] = user[l + 1].z();
    uw_[l] = shared && weights ? std::clamp((*weights)[l + 1], 0.0f, 1.0f) : 1.0f;
    userWeight_[l + 1] += uw_[l];
  }
  ux_[L - 1] = uy_[L - 1] = uz_[L - 1] = uw_[L - 1] = 0.0f;
  if (userFrames_ < userCapacity_) {
    float* kept = pushedFrames_.data() + userFrames_ * kPushedStride;
    std::copy_n(ux_.data(), L, kept);
    std::copy_n(uy_.data(), L, kept + L);
    std::copy_n(uz_.data(), L, kept + 2 * L);
    std::copy_n(uw_.data(), L, kept + 3 * L);
    bandLoOf_[userFrames_] = static_cast<std::uint32_t>(lo);
  }

  // diag = G(a-1, b-1), left = G(a, b-1); before the first frame a virtual G(0,0) = 0 starts the
  // path at (1,1). Cells outside the previous band are +inf (kept so below).
  alignas(32) float diag[L], left[L], colMin[L];
  const float diag0 = userFrames_ == 0 ? 0.0f : kInf;
  for (std::size_t l = 0; l < L; ++l) {
    diag[l] = lo > 0 ? column_[(lo - 1) * L + l] : diag0;
    left[l] = kInf;
    colMin[l] = kInf;
  }

  if (shared) {
    best_ =
        lo + updateBandShared(expert_.data() + lo * kStride, column_.data() + lo * L, hi - lo + 1,
                              ux_.data(), uy_.data(), uz_.data(), uw_.data(), diag, left);
  } else {
    updateBandPerJoint(expert_.data() + lo * kStride, column_.data() + lo * L, hi - lo + 1,
                       ux_.data(), uy_.data(), uz_.data(), diag, left, colMin);
    for (std::size_t l = 0; l < L; ++l) columnMin_[l] = colMin[l];
  }

  if (banded && userFrames_ > 0) {
    // Keep every cell outside the band at +inf for the next column.
    for (std::size_t b = bandLo_; b <= bandHi_; ++b) {
      if (b < lo || b > hi) std::fill_n(column_.data() + b * L, L, kInf);
    }
  }
  bandLo_ = lo;
  bandHi_ = hi;
  ++userFrames_;
  if (banded) centre_ = shared ? best_ : argminOfSummedColumn(lo, hi);
}

std::size_t IdtwBank::argminOfSummedColumn(std::size_t lo, std::size_t hi) const noexcept {
  std::size_t best = lo;
  float bestSum = kInf;
  for (std::size_t b = lo; b <= hi; ++b) {
    const float* g = column_.data() + b * L;
    float sum = 0.0f;
    for (std::size_t l = 0; l < L; ++l) sum += g[l];
    if (sum < bestSum) {
      bestSum = sum;
      best = b;
    }
  }
  return best;
}

std::size_t IdtwBank::bestExpertFrame() const noexcept {
  if (userFrames_ == 0) return 0;
  if (path_ == WarpPath::Shared) return best_;
  if (window_ != 0 && window_ < expertFrames_) return centre_;
  return argminOfSummedColumn(bandLo_, bandHi_);
}

JointCosts IdtwBank::normalised(const float* g) const noexcept {
  JointCosts d{};
  for (std::size_t l = 0; l + 1 < L; ++l) {
    const float w = userWeight_[l + 1];
    d[l + 1] = w > 0 && std::isfinite(g[l]) ? g[l] / w : 0.0f;
  }
  return d;
}

JointCosts IdtwBank::costs() const noexcept {
  if (userFrames_ == 0) return JointCosts{};
  if (path_ == WarpPath::Shared) return normalised(column_.data() + best_ * L);
  return normalised(columnMin_.data());
}

JointCosts IdtwBank::closedCosts() const noexcept {
  if (userFrames_ == 0) return JointCosts{};
  // G(N, b) beyond the band: only horizontal steps remain (the previous column is +inf there).
  alignas(32) float g[L], c[L];
  const float* last = column_.data() + bandHi_ * L;
  std::copy_n(last, L, g);
  for (std::size_t b = bandHi_ + 1; b < expertFrames_; ++b) {
    localCostsAt(b, c);
    for (std::size_t l = 0; l < L; ++l) g[l] += c[l];
  }
  return normalised(g);
}

bool IdtwBank::closedMovementCosts(std::span<const JointCosts> moving, JointCosts& costs,
                                   JointCosts& share, BareCosts* bare) const noexcept {
  costs = JointCosts{};
  share = JointCosts{};
  if (bare) *bare = BareCosts{};
  const std::size_t m = expertFrames_, n = userFrames_;
  if (path_ != WarpPath::Shared || n == 0 || n > userCapacity_ || moving.size() < m) return false;
  const bool banded = window_ != 0 && window_ < m;
  const std::size_t width = banded ? window_ : m;
  // One replay cell: r[0] the path's total, r[1 + l] sum moving * c, r[1 + L + l] sum moving * w,
  // r[1 + 2L + l] sum w, for lane l. Cells outside the previous column's band are +inf in the
  // total, as in push().
  auto cell = [&](std::size_t b) { return replay_.data() + b * kReplayStride; };
  for (std::size_t b = 0; b < m; ++b) cell(b)[0] = kInf;
  alignas(32) float c[L];
  // As update4 (idtw_shared.cpp): two saved rows of G(a-1, .), the diagonal and the one above,
  // swapped per cell; the left neighbour is the cell just written.
  float bufA[kReplayStride], bufB[kReplayStride];
  float* diag = bufA;
  float* up = bufB;
  auto extend = [&](float* out, const float* pred, const float* u, std::size_t b) {
    // The path's total: the same sum as the kernel's (c[kTotal] + the predecessor's total).
    out[0] = c[kTotal] + pred[0];
    const float* e = expert_.data() + b * kStride;
    const float* w = u + 3 * L;
    for (std::size_t l = 0; l + 1 < L; ++l) {
      const float mv = moving[b][l + 1];
      out[1 + l] = pred[1 + l] + mv * c[l];
      out[1 + L + l] = pred[1 + L + l] + mv * w[l];
      out[1 + 2 * L + l] = pred[1 + 2 * L + l] + w[l];
      const float c0 =
          w[l] * e[3 * L + l] * std::max(0.0f, laneDistance(e, u, u + L, u + 2 * L, l) - tau_[l]);
      out[1 + 3 * L + l] = pred[1 + 3 * L + l] + c0;
      out[1 + 4 * L + l] = pred[1 + 4 * L + l] + mv * c0;
    }
  };
  std::size_t prevLo = 0, prevHi = 0;
  const float* u = nullptr;
  for (std::size_t a = 0; a < n; ++a) {
    u = pushedFrames_.data() + a * kPushedStride;
    const std::size_t lo = bandLoOf_[a], hi = lo + width - 1;
    if (lo > 0) {
      std::copy_n(cell(lo - 1), kReplayStride, diag);
    } else {
      std::fill_n(diag, kReplayStride, 0.0f);
      diag[0] = a == 0 ? 0.0f : kInf;
    }
    const float* left = nullptr;  // G(a, lo - 1): outside the band, +inf
    for (std::size_t b = lo; b <= hi; ++b) {
      localCost(expert_.data() + b * kStride, u, u + L, u + 2 * L, u + 3 * L, c);
      float* g = cell(b);
      std::copy_n(g, kReplayStride, up);
      // push()'s choice (idtw_shared.cpp): ties to the diagonal, then to the user's step.
      const float* pred = up[0] < diag[0] ? up : diag;
      if (left && left[0] < pred[0]) pred = left;
      extend(g, pred, u, b);
      left = g;
      std::swap(diag, up);
    }
    if (banded && a > 0) {
      for (std::size_t b = prevLo; b <= prevHi; ++b)
        if (b < lo || b > hi) cell(b)[0] = kInf;
    }
    prevLo = lo;
    prevHi = hi;
  }
  // Closed at the expert's end: horizontal steps from the band's end (closedCosts()).
  float end[kReplayStride];
  std::copy_n(cell(prevHi), kReplayStride, end);
  for (std::size_t b = prevHi + 1; b < m; ++b) {
    localCost(expert_.data() + b * kStride, u, u + L, u + 2 * L, u + 3 * L, c);
    extend(end, end, u, b);
  }
  for (std::size_t l = 0; l + 1 < L; ++l) {
    const float movingCost = end[1 + l], movingWeight = end[1 + L + l], weight = end[1 + 2 * L + l];
    const float userWeight = userWeight_[l + 1];
    if (bare && userWeight > 0 && std::isfinite(end[0]))
      bare->whole[l + 1] = end[1 + 3 * L + l] / userWeight;
    if (!(movingWeight > 0) || !(userWeight > 0) || !std::isfinite(movingCost)) continue;
    costs[l + 1] = movingCost / movingWeight * (weight / userWeight);
    share[l + 1] = movingWeight / weight;
    if (bare)
      bare->overMovement[l + 1] = end[1 + 4 * L + l] / movingWeight * (weight / userWeight);
  }
  return true;
}

JointCosts IdtwBank::localCosts(std::size_t expertFrame) const noexcept {
  JointCosts out{};
  if (userFrames_ == 0 || expertFrame >= expertFrames_) return out;
  alignas(32) float c[L];
  localCostsAt(expertFrame, c);
  for (std::size_t l = 0; l + 1 < L; ++l) out[l + 1] = c[l];
  return out;
}

void IdtwBank::localCostsAt(std::size_t expertFrame, float* c) const noexcept {
  const float* e = expert_.data() + expertFrame * kStride;
  if (path_ == WarpPath::Shared) {
    localCost(e, ux_.data(), uy_.data(), uz_.data(), uw_.data(), c);
  } else {
    for (std::size_t l = 0; l < L; ++l)
      c[l] = laneDistance(e, ux_.data(), uy_.data(), uz_.data(), l);
  }
}

float IdtwBank::localJointCost(std::size_t expertFrame, std::size_t joint) const noexcept {
  if (userFrames_ == 0 || expertFrame >= expertFrames_ || joint == 0 || joint >= kJointCount)
    return 0.0f;
  // The kernel's lane (idtw_kernels.hpp localCost), the same operations in the same order.
  const std::size_t l = joint - 1;
  const float* e = expert_.data() + expertFrame * kStride;
  const float d = laneDistance(e, ux_.data(), uy_.data(), uz_.data(), l);
  if (path_ != WarpPath::Shared) return d;
  const float w = uw_[l] * e[3 * L + l];
  return w * std::max(0.0f, d - e[4 * L + l]);
}

}  // namespace tandem
