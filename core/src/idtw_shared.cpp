// Shared mode's column update (idtw_kernels.hpp), the per-frame cost of full-width grading: 20
// lanes per expert frame, M = 5,400 frames. On x86-64 with AVX-512 or AVX2 the row of 20 lanes
// is held in GCC/Clang vector types of that width (16 + 4, 8 + 8 + 4); the three rows a cell
// needs (diagonal, above, left) stay in registers and the predecessor is chosen by masks,
// neither by a branch nor by reloading the row just written. Elsewhere a portable kernel.
// Each width does the same operations in the same order per lane as localCost (no fused
// multiply-adds: core/CMakeLists.txt), so every variant gives the same values bit for bit
// (tests/unit/idtw_kernels_test.cpp compares them; idtw_test.cpp compares the bank with a
// cell-by-cell reference).

#include <array>
#include <cstdint>
#include <cstring>
#include <utility>

#include "idtw_kernels.hpp"

// Every function taking or returning these vectors is inlined into a kernel (internal linkage),
// so GCC's note that wide vectors are passed differently with and without AVX does not apply.
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wunknown-warning-option"
#endif
#pragma GCC diagnostic ignored "-Wpsabi"

namespace tandem::idtw {
namespace {

using V16 = float __attribute__((vector_size(64)));
using V8 = float __attribute__((vector_size(32)));
using V4 = float __attribute__((vector_size(16)));

template <class V>
constexpr std::size_t kWidth = sizeof(V) / sizeof(float);

// Lanes 0-15 as 16 / K vectors of K floats, lanes 16-19 (19: the total) as one of 4.
template <class V>
struct Row {
  static constexpr std::size_t kParts = 16 / kWidth<V>;
  V lo[kParts];
  V4 hi;
};

template <class T>
[[gnu::always_inline]] inline T load(const float* p) noexcept {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class V>
[[gnu::always_inline]] inline Row<V> loadRow(const float* p) noexcept {
  Row<V> r;
  for (std::size_t k = 0; k < Row<V>::kParts; ++k) r.lo[k] = load<V>(p + k * kWidth<V>);
  r.hi = load<V4>(p + 16);
  return r;
}

template <class V>
[[gnu::always_inline]] inline void storeRow(float* p, const Row<V>& r) noexcept {
  for (std::size_t k = 0; k < Row<V>::kParts; ++k)
    std::memcpy(p + k * kWidth<V>, &r.lo[k], sizeof(V));
  std::memcpy(p + 16, &r.hi, sizeof r.hi);
}

// x where take (all bits set), else y, lane by lane.
template <class V, class M>
[[gnu::always_inline]] inline V select(const M& take, const V& x, const V& y) noexcept {
  return reinterpret_cast<V>((take & reinterpret_cast<M>(x)) | (~take & reinterpret_cast<M>(y)));
}

template <class V>
[[gnu::always_inline]] inline Row<V> select(bool take, const Row<V>& x, const Row<V>& y) noexcept {
  using M = decltype(V{} < V{});
  using M4 = decltype(V4{} < V4{});
  const std::int32_t m = -static_cast<std::int32_t>(take);
  Row<V> r;
  for (std::size_t k = 0; k < Row<V>::kParts; ++k) r.lo[k] = select(M{} + m, x.lo[k], y.lo[k]);
  r.hi = select(M4{} + m, x.hi, y.hi);
  return r;
}

template <class V>
[[gnu::always_inline]] inline Row<V> add(const Row<V>& x, const Row<V>& y) noexcept {
  Row<V> r;
  for (std::size_t k = 0; k < Row<V>::kParts; ++k) r.lo[k] = x.lo[k] + y.lo[k];
  r.hi = x.hi + y.hi;
  return r;
}

// localCost for the lanes of one vector (e: its first lane): the same operations in order.
template <class V>
[[gnu::always_inline]] inline void laneCost(const V& ux, const V& uy, const V& uz, const V& uw,
                                            const float* e, V& c, V& t) noexcept {
  using M = decltype(V{} < V{});
  const V dx = ux - load<V>(e), dy = uy - load<V>(e + L), dz = uz - load<V>(e + 2 * L);
  const V d2 = dx * dx + dy * dy + dz * dz;
  V d;
  for (std::size_t k = 0; k < kWidth<V>; ++k) d[k] = std::sqrt(d2[k]);
  const V w = uw * load<V>(e + 3 * L);
  const V over = d - load<V>(e + 4 * L);
  const V zero = V{} + 0.0f;
  c = w * select(M(zero < over), over, zero);  // std::max(0, over): NaN to 0 as there
  t = c + kPathTieBreak * w * d;
}

// localCost's tree over the tie-broken lanes t: 8 + 8, + the last 4, + the upper 4, then
// (0 + 2) + (1 + 3).
template <class V>
[[gnu::always_inline]] inline float total(const Row<V>& t) noexcept {
  static_assert(kWidth<V> == 16 || kWidth<V> == 8);
  V8 s8;
  if constexpr (kWidth<V> == 16) {
    s8 = __builtin_shufflevector(t.lo[0], t.lo[0], 0, 1, 2, 3, 4, 5, 6, 7) +
         __builtin_shufflevector(t.lo[0], t.lo[0], 8, 9, 10, 11, 12, 13, 14, 15);
  } else {
    s8 = t.lo[0] + t.lo[1];
  }
  const V4 a = __builtin_shufflevector(s8, s8, 0, 1, 2, 3);  // lanes 0-3 of the 8-lane sum
  const V4 b = __builtin_shufflevector(s8, s8, 4, 5, 6, 7);  // and 4-7
  const V4 s4 = (a + t.hi) + b;
  return (s4[0] + s4[2]) + (s4[1] + s4[3]);
}

template <class V>
[[gnu::always_inline]] inline std::size_t update(const float* __restrict e, float* __restrict g,
                                                 std::size_t count, const float* ux,
                                                 const float* uy, const float* uz, const float* uw,
                                                 const float* diag0, const float* left0) noexcept {
  const Row<V> x = loadRow<V>(ux), y = loadRow<V>(uy), z = loadRow<V>(uz), w = loadRow<V>(uw);
  Row<V> diag = loadRow<V>(diag0), left = loadRow<V>(left0);
  float diagT = diag0[kTotal], leftT = left0[kTotal];
  float bestTotal = kInf;
  std::size_t best = 0;
  for (std::size_t b = 0; b < count; ++b, e += kStride, g += L) {
    Row<V> c, t;
    for (std::size_t k = 0; k < Row<V>::kParts; ++k) {
      laneCost(x.lo[k], y.lo[k], z.lo[k], w.lo[k], e + k * kWidth<V>, c.lo[k], t.lo[k]);
    }
    laneCost(x.hi, y.hi, z.hi, w.hi, e + 16, c.hi, t.hi);
    const float sum = total(t);
    c.hi[3] = sum;

    const Row<V> up = loadRow<V>(g);
    const float upT = up.hi[3];
    // Ties go to the diagonal, then to the user's step (the expert's timing kept).
    const bool takeUp = upT < diagT;
    Row<V> pred = select(takeUp, up, diag);
    float predT = takeUp ? upT : diagT;
    const bool takeLeft = leftT < predT;
    pred = select(takeLeft, left, pred);
    predT = takeLeft ? leftT : predT;
    left = add(c, pred);
    storeRow(g, left);
    leftT = sum + predT;  // the same sum as the total lane just stored
    if (leftT < bestTotal) {
      bestTotal = leftT;
      best = b;
    }
    diag = up;
    diagT = upT;
  }
  return best;
}

// The portable kernel (SSE2, NEON): with 4-float registers the three rows and the user's frame
// do not fit in the register file, so the rows stay in memory and the predecessor is picked by
// pointer; localCost itself, auto-vectorised.
std::size_t update4(const float* __restrict e, float* __restrict g, std::size_t count,
                    const float* __restrict ux, const float* __restrict uy,
                    const float* __restrict uz, const float* __restrict uw,
                    const float* __restrict diag0, const float* __restrict left0) noexcept {
  alignas(16) float c[L];
  // Two rows of saved G(a-1, .): the diagonal (b-1) and the one above (b), swapped per cell;
  // the left neighbour G(a, b-1) is the row just written.
  alignas(16) float bufA[L], bufB[L];
  std::memcpy(bufA, diag0, sizeof bufA);
  float* diag = bufA;
  float* up = bufB;
  const float* left = left0;
  float diagT = diag0[kTotal], leftT = left0[kTotal];
  float bestTotal = kInf;
  std::size_t best = 0;
  for (std::size_t b = 0; b < count; ++b, e += kStride, g += L) {
    localCost(e, ux, uy, uz, uw, c);
    std::memcpy(up, g, sizeof bufB);
    const float upT = up[kTotal];
    // Ties go to the diagonal, then to the user's step (the expert's timing kept).
    const float* pred = diag;
    float predT = diagT;
    if (upT < predT) pred = up, predT = upT;
    if (leftT < predT) pred = left, predT = leftT;
    for (std::size_t l = 0; l < L; ++l) g[l] = c[l] + pred[l];
    leftT = c[kTotal] + predT;  // the same sum as the total lane just stored
    if (leftT < bestTotal) {
      bestTotal = leftT;
      best = b;
    }
    diagT = upT;
    left = g;
    std::swap(diag, up);
  }
  return best;
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("avx2"))) std::size_t update8(const float* e, float* g, std::size_t n,
                                                    const float* ux, const float* uy,
                                                    const float* uz, const float* uw,
                                                    const float* d, const float* l) noexcept {
  return update<V8>(e, g, n, ux, uy, uz, uw, d, l);
}

__attribute__((target("avx512f,avx512vl"))) std::size_t update16(const float* e, float* g,
                                                                 std::size_t n, const float* ux,
                                                                 const float* uy, const float* uz,
                                                                 const float* uw, const float* d,
                                                                 const float* l) noexcept {
  return update<V16>(e, g, n, ux, uy, uz, uw, d, l);
}

#endif

// The kernels this processor runs, widest first (the baseline binary stays x86-64 SSE2).
struct Kernels {
  std::array<SharedKernel, 3> list{};
  std::size_t count = 0;
  Kernels() noexcept {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl")) {
      list[count++] = {"avx512", update16};
    }
    if (__builtin_cpu_supports("avx2")) list[count++] = {"avx2", update8};
#endif
    list[count++] = {"portable", update4};
  }
};

// Built on first use (not at static initialisation, whose order across files is unspecified).
const Kernels& kernels() noexcept {
  static const Kernels k;
  return k;
}

}  // namespace

std::size_t updateBandShared(const float* e, float* g, std::size_t count, const float* ux,
                             const float* uy, const float* uz, const float* uw, const float* diag0,
                             const float* left0) noexcept {
  return kernels().list[0].update(e, g, count, ux, uy, uz, uw, diag0, left0);
}

std::span<const SharedKernel> sharedKernels() noexcept {
  return {kernels().list.data(), kernels().count};
}

}  // namespace tandem::idtw
