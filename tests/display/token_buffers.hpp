#pragma once
// Four tokens as a GBM surface's buffers, for the scan-out over the fake kernel (fake_drm.hpp):
// swapAndLock() locks the next free one, framebuffer() gives each its own id.

#include <array>
#include <cstddef>
#include <cstdint>

#include "kms_scanout.hpp"

namespace tandem::display::test {

class TokenBuffers final : public ScanoutBuffers {
 public:
  FlipTracker::Buffer swapAndLock() noexcept override {
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      const std::size_t i = (next_ + k) % slots_.size();
      if (!locked_[i]) {
        locked_[i] = true;
        next_ = i + 1;
        return &slots_[i];
      }
    }
    return nullptr;
  }
  void release(FlipTracker::Buffer b) noexcept override { locked_[index(b)] = false; }
  std::uint32_t framebuffer(FlipTracker::Buffer b) noexcept override {
    return 100 + static_cast<std::uint32_t>(index(b));
  }

 private:
  std::size_t index(FlipTracker::Buffer b) const noexcept {
    return static_cast<std::size_t>(static_cast<const int*>(b) - slots_.data());
  }
  std::array<int, 4> slots_{};
  std::array<bool, 4> locked_{};
  std::size_t next_ = 0;
};

}  // namespace tandem::display::test
