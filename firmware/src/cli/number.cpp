#include "cli/number.hpp"

#include <charconv>
#include <cmath>
#include <string>

namespace tandem::cli {

Result<double> parseNumber(std::string_view text, std::string_view what) {
  double v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
    return fail(ErrorCode::InvalidArgument,
                std::string(what) + ": '" + std::string(text) + "' is not a number");
  }
  return v;
}

}  // namespace tandem::cli
