#pragma once
// Reading 16-bit grey PNGs (depth in millimetres, as `tandem simulate` writes) for the tools.

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace tandem::io {

struct Gray16Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> pixels;  // row-major, host order
};

// Refuses (BadInput, with the file's name) anything but an 8- or 16-bit single-channel PNG of at
// most 4096x4096; 8-bit grey is widened as it is (0..255 mm is not depth; it is refused too).
Result<void> readPngGray16(const std::string& path, Gray16Image& out);

}  // namespace tandem::io
