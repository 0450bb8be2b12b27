#pragma once
// Order statistics, written once for the whole tree. Each works in place on the caller's buffer
// (partial sorting, no allocation), so the per-frame path may use them on its fixed scratch.

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <span>

namespace tandem {

// The median of values: the middle one for an odd count, the mean of the two middle ones for an
// even count, 0 for none. Reorders values.
template <typename T>
[[nodiscard]] T median(std::span<T> values) noexcept {
  const std::size_t n = values.size();
  if (n == 0) return T{};
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (n % 2 == 1) return *mid;
  const T lower = *std::max_element(values.begin(), mid);
  return static_cast<T>((lower + *mid) / 2);
}

template <typename Range>
[[nodiscard]] auto median(Range& values) noexcept {
  return median(std::span(std::data(values), std::size(values)));
}

}  // namespace tandem
