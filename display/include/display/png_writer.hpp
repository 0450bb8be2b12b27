#pragma once
// The one PNG writer of the project (screens, depth frames, false-colour frames), through
// libpng's simplified API: no setjmp/longjmp across C++ frames, errors come back as messages.
// Off the frame path (it writes files). Rows are top first, tightly packed.

#include <cstdint>
#include <span>
#include <string>

#include "core/result.hpp"
#include "display/geometry.hpp"

namespace tandem::display {

// 8-bit RGBA (a rendered screen read back).
Result<void> writePng(const std::string& path, Size size, std::span<const std::uint8_t> rgba);
// 8-bit RGB (false-colour depth).
Result<void> writePngRgb8(const std::string& path, Size size, std::span<const std::uint8_t> rgb);
// 16-bit grey, stored as given (depth in millimetres, raw disparity).
Result<void> writePngGray16(const std::string& path, Size size,
                            std::span<const std::uint16_t> grey);

}  // namespace tandem::display
