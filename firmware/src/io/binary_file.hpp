#pragma once
// Whole small files as bytes: reading with a size limit (regular files only, no symlink followed
// at the last component), and writing atomically so that a power cut leaves the old file or the
// new one, never a mix (SPEC §12): a temporary file in the same folder, fsync, rename over the
// name, fsync of the folder.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace tandem::io {

Result<std::vector<std::byte>> readBinaryFile(const std::string& path, std::size_t maxBytes);

Result<void> writeFileAtomically(const std::string& path, std::span<const std::byte> bytes);

// Creates the folder and its parents (mode 0755) when missing.
Result<void> makeFolders(const std::string& path);

}  // namespace tandem::io
