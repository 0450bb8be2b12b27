#include <time.h>

#include "input/button_inputs.hpp"

namespace tandem::input {

std::int64_t monotonicNowUs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

}  // namespace tandem::input
