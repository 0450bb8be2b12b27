#pragma once
// Numbers written by a person: an option's value, a list of session costs.

#include <string_view>

#include "core/result.hpp"

namespace tandem::cli {

// Parses a whole decimal number or reports which option (or input) was wrong.
Result<double> parseNumber(std::string_view text, std::string_view what);

}  // namespace tandem::cli
