#pragma once
// A folder of depth frames as `tandem simulate` writes them and UTD-MHAD holds them: one
// NNNNNN.png per frame (16-bit grey, millimetres), in the order of their names.

#include <filesystem>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace tandem::io {

// The NNNNNN.png files of dir (digits only before .png), sorted; BadInput when dir cannot be
// listed.
Result<std::vector<std::filesystem::path>> listDepthFrames(const std::string& dir);

}  // namespace tandem::io
