// Every implementation of the shared column update that this processor runs (AVX-512, AVX2,
// portable) gives the same G and the same best cell, bit for bit, as the portable one and as
// localCost's definition, on random columns with dead zones, lost and Inferred confidences,
// +inf cells and ties.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "idtw_kernels.hpp"

namespace tandem::idtw {
namespace {

struct Column {
  std::vector<float> expert, g;
  std::array<float, L> ux{}, uy{}, uz{}, uw{}, diag{}, left{};
};

Column randomColumn(std::mt19937& rng, std::size_t frames) {
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), cost(0.0f, 40.0f), tau(0.0f, 0.3f);
  std::uniform_int_distribution<int> pick(0, 9);
  auto weight = [&] {
    const int p = pick(rng);
    return p == 0 ? 0.0f : p == 1 ? 0.25f : 1.0f;
  };
  Column c;
  c.expert.resize(frames * kStride);
  c.g.resize(frames * L);
  for (std::size_t b = 0; b < frames; ++b) {
    float* e = c.expert.data() + b * kStride;
    for (std::size_t l = 0; l + 1 < L; ++l) {
      e[l] = unit(rng), e[L + l] = unit(rng), e[2 * L + l] = unit(rng);
      e[3 * L + l] = weight();
      e[4 * L + l] = pick(rng) < 3 ? 2.0f : tau(rng);  // some cells wholly inside the dead zone
    }
    for (std::size_t l = 0; l < L; ++l) {
      // Equal totals in runs of cells (ties), and cells outside the previous band.
      c.g[b * L + l] = pick(rng) == 0 ? kInf : static_cast<float>(static_cast<int>(cost(rng)));
    }
  }
  for (std::size_t l = 0; l + 1 < L; ++l) {
    c.ux[l] = unit(rng), c.uy[l] = unit(rng), c.uz[l] = unit(rng), c.uw[l] = weight();
    c.diag[l] = cost(rng);
    c.left[l] = kInf;
  }
  c.diag[kTotal] = cost(rng);
  c.left[kTotal] = kInf;
  return c;
}

std::size_t run(const SharedKernel& k, Column& c) {
  return k.update(c.expert.data(), c.g.data(), c.g.size() / L, c.ux.data(), c.uy.data(),
                  c.uz.data(), c.uw.data(), c.diag.data(), c.left.data());
}

TEST(IdtwKernels, EveryWidthGivesThePortableKernelsValuesBitForBit) {
  const auto kernels = sharedKernels();
  ASSERT_FALSE(kernels.empty());
  EXPECT_STREQ(kernels.back().name, "portable");
  for (const SharedKernel& k : kernels) std::printf("shared kernel available: %s\n", k.name);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const Column start = randomColumn(rng, 1 + static_cast<std::size_t>(trial) * 7);
    Column reference = start;
    const std::size_t best = run(kernels.back(), reference);
    for (const SharedKernel& k : kernels) {
      Column c = start;
      EXPECT_EQ(run(k, c), best) << k.name << " trial " << trial;
      ASSERT_EQ(std::memcmp(c.g.data(), reference.g.data(), c.g.size() * sizeof(float)), 0)
          << k.name << " trial " << trial;
    }
  }
}

// The portable kernel's first cell is localCost plus the chosen predecessor (here the diagonal,
// the only finite one): the definition, lane by lane.
TEST(IdtwKernels, TheFirstCellIsTheLocalCostPlusTheDiagonal) {
  std::mt19937 rng(9);
  Column c = randomColumn(rng, 1);
  std::fill(c.g.begin(), c.g.end(), kInf);
  float local[L];
  localCost(c.expert.data(), c.ux.data(), c.uy.data(), c.uz.data(), c.uw.data(), local);
  for (const SharedKernel& k : sharedKernels()) {
    Column run1 = c;
    EXPECT_EQ(run(k, run1), 0u);
    for (std::size_t l = 0; l < L; ++l) EXPECT_EQ(run1.g[l], local[l] + c.diag[l]) << k.name << l;
  }
}

}  // namespace
}  // namespace tandem::idtw
