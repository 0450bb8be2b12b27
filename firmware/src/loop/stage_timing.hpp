#pragma once
// Per-stage timing counters (SPEC §11, STYLE.md §8 after PX4's perf counters): a fixed histogram
// per stage with log-spaced buckets, 1 us to about 4 s at 8 buckets per octave (quantiles within
// 9 %), so recording is an increment and p50/p99 come without storing samples.
// \context record() from the loop thread; quantile() from anywhere after the loop stopped.

#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace tandem::loop {

class Histogram {
 public:
  static constexpr int kPerOctave = 8;
  static constexpr int kBuckets = 22 * kPerOctave;  // 2^22 us ~ 4.2 s

  void record(double us) noexcept {
    ++counts_[static_cast<std::size_t>(bucketOf(us))];
    ++total_;
  }
  std::uint64_t count() const noexcept { return total_; }
  // The upper edge of the bucket holding quantile q (0..1); 0 when empty.
  double quantile(double q) const noexcept {
    if (total_ == 0) return 0;
    const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total_)));
    std::uint64_t seen = 0;
    for (int b = 0; b < kBuckets; ++b) {
      seen += counts_[static_cast<std::size_t>(b)];
      if (seen >= std::max<std::uint64_t>(rank, 1)) return upperEdge(b);
    }
    return upperEdge(kBuckets - 1);
  }
  void reset() noexcept {
    counts_ = {};
    total_ = 0;
  }

 private:
  static int bucketOf(double us) noexcept {
    if (!(us > 1.0)) return 0;
    const int b = static_cast<int>(std::ceil(std::log2(us) * kPerOctave));
    return b < 0 ? 0 : (b >= kBuckets ? kBuckets - 1 : b);
  }
  static double upperEdge(int b) noexcept { return std::exp2(static_cast<double>(b) / kPerOctave); }

  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t total_ = 0;
};

// The loop's stages, in the order of a frame (SPEC §1).
enum class Stage : std::uint8_t {
  Sensors,
  Tracking,
  Pairing,
  Calibration,
  Voting,
  Grading,
  Screen,
  Render
};
inline constexpr std::size_t kStageCount = 8;
inline constexpr std::array<std::string_view, kStageCount> kStageNames = {
    "sensors", "tracking", "pairing", "calibration", "voting", "grading", "screen", "render"};

struct LoopTimings {
  std::array<Histogram, kStageCount> stages;
  Histogram latency;  // sensor frame complete -> its screen frame shown (page flip), us
  Histogram stepCpu;  // the loop thread's processor time per step, us (loop/step_meter.hpp)
  Histogram& operator[](Stage s) noexcept { return stages[static_cast<std::size_t>(s)]; }
  const Histogram& operator[](Stage s) const noexcept {
    return stages[static_cast<std::size_t>(s)];
  }
};

}  // namespace tandem::loop
