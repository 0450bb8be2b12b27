#pragma once
// The column updates of IdtwBank (core/idtw.hpp), shared by idtw.cpp and idtw_shared.cpp.
// Expert storage per frame: x, y, z, confidence w and dead zone, 20 lanes each (lane l grades
// joint l + 1; lane 19 pads, or in Shared mode holds the summed cost).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

#include "core/idtw.hpp"

namespace tandem::idtw {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::size_t L = IdtwBank::kLanes;
constexpr std::size_t kTotal = L - 1;   // Shared mode: the summed cost's lane
constexpr std::size_t kStride = 5 * L;  // expert storage per frame: x, y, z, w, dead zone
static_assert(L == 20);

// Within the dead zone many cells cost exactly 0, and a path or a best match chosen among equal
// zeros would lag at the first of them (a band stuck at the routine's start). The path is
// therefore chosen on the summed cost plus this small share of the raw distances: inside the
// noise floor it follows the closest match; outside, the graded costs dominate.
constexpr float kPathTieBreak = 0.05f;

// One lane's distance ||J_i(U_a) - J_i(E_b)|| (paper eq. 5's local cost; e: expert frame b's
// block, ux/uy/uz: the user's frame, lane l).
inline float laneDistance(const float* e, const float* ux, const float* uy, const float* uz,
                          std::size_t l) noexcept {
  const float dx = ux[l] - e[l];
  const float dy = uy[l] - e[L + l];
  const float dz = uz[l] - e[2 * L + l];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The weighted local cost with its dead zone; lane kTotal the sum of the others plus the tie
// break (it only chooses the path; each joint's lane holds its graded cost). The sum is a fixed
// tree over the lanes (8 + 8, + the last 4, + the upper 4, then (0 + 2) + (1 + 3)), the same one
// the vector kernels compute, so the scalar and vector paths agree bit for bit.
inline void localCost(const float* __restrict e, const float* __restrict ux,
                      const float* __restrict uy, const float* __restrict uz,
                      const float* __restrict uw, float* __restrict c) noexcept {
  const float* __restrict tau = e + 4 * L;  // this expert frame's dead zone
  float t[L];
  for (std::size_t l = 0; l < L; ++l) {
    const float d = laneDistance(e, ux, uy, uz, l);
    const float w = uw[l] * e[3 * L + l];  // 0 in the last lane (padding)
    c[l] = w * std::max(0.0f, d - tau[l]);
    t[l] = c[l] + kPathTieBreak * w * d;
  }
  for (std::size_t l = 0; l < 8; ++l) t[l] += t[l + 8];
  for (std::size_t l = 0; l < 4; ++l) t[l] += t[l + 16];
  for (std::size_t l = 0; l < 4; ++l) t[l] += t[l + 4];
  c[kTotal] = (t[0] + t[2]) + (t[1] + t[3]);
}

// Shared mode's update of `count` expert frames from the band's start (idtw_shared.cpp): one path
// for all joints, chosen on the summed lane; every lane carried along the chosen predecessor.
// diag0 and left0: G(a-1, lo-1) and G(a, lo-1). Returns the band's best cell (lowest total).
std::size_t updateBandShared(const float* e, float* g, std::size_t count, const float* ux,
                             const float* uy, const float* uz, const float* uw, const float* diag0,
                             const float* left0) noexcept;

// updateBandShared's implementations this processor runs, widest first (the first is the one
// used); all give the same values bit for bit (tests/unit/idtw_kernels_test.cpp).
struct SharedKernel {
  const char* name;
  std::size_t (*update)(const float* e, float* g, std::size_t count, const float* ux,
                        const float* uy, const float* uz, const float* uw, const float* diag0,
                        const float* left0) noexcept;
};
std::span<const SharedKernel> sharedKernels() noexcept;

}  // namespace tandem::idtw
