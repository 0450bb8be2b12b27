#include "routines/library.hpp"

#include <algorithm>
#include <system_error>

#include "core/routine_file.hpp"
#include "io/binary_file.hpp"
#include "io/sha256.hpp"

namespace tandem::routines {

const LibraryEntry* Library::find(std::string_view id) const {
  for (const LibraryEntry& e : routines) {
    if (e.routine.id == id) return &e;
  }
  return nullptr;
}

std::size_t Library::longestFrames() const {
  std::size_t n = 0;
  for (const LibraryEntry& e : routines) n = std::max(n, e.routine.frames.size());
  return n;
}

std::vector<std::filesystem::path> libraryFolders(const std::string& shippedDir,
                                                  const std::string& stateDir) {
  return {std::filesystem::path(shippedDir), std::filesystem::path(stateDir) / "routines"};
}

Library loadLibrary(const std::vector<std::filesystem::path>& folders) {
  Library lib;
  for (const std::filesystem::path& folder : folders) {
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec)) continue;  // none there yet
    std::vector<std::filesystem::path> files;
    for (auto it = std::filesystem::directory_iterator(folder, ec);
         !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
      const auto& p = it->path();
      if (p.extension() == kRoutineExtension && !p.filename().string().starts_with(".")) {
        files.push_back(p);
      }
    }
    if (ec) {
      lib.refused.push_back({folder, "cannot list the folder: " + ec.message()});
      continue;
    }
    std::sort(files.begin(), files.end());  // a stable order whatever the file system's
    for (const auto& path : files) {
      auto bytes = io::readBinaryFile(path.string(), kMaxRoutineFileBytes);
      if (!bytes) {
        lib.refused.push_back({path, bytes.error().message});
        continue;
      }
      auto routine = decodeRoutine(*bytes, io::sha256Hex);
      if (!routine) {
        lib.refused.push_back({path, routine.error().message});
        continue;
      }
      LibraryEntry entry{path, contentHash(*routine, io::sha256Hex), std::move(*routine)};
      auto same =
          std::find_if(lib.routines.begin(), lib.routines.end(),
                       [&](const LibraryEntry& e) { return e.routine.id == entry.routine.id; });
      if (same == lib.routines.end()) {
        lib.routines.push_back(std::move(entry));
      } else if (entry.routine.version >= same->routine.version) {
        // Later folders (the box's own) win a tie: an installed update replaces the shipped one.
        lib.shadowed.push_back(
            {same->path, "routine '" + same->routine.id + "' version " +
                             std::to_string(same->routine.version) + " is replaced by version " +
                             std::to_string(entry.routine.version) + " in " + entry.path.string()});
        *same = std::move(entry);
      } else {
        lib.shadowed.push_back(
            {entry.path, "routine '" + entry.routine.id + "' version " +
                             std::to_string(entry.routine.version) + " is older than version " +
                             std::to_string(same->routine.version) + " in " + same->path.string()});
      }
    }
  }
  std::sort(lib.routines.begin(), lib.routines.end(),
            [](const LibraryEntry& a, const LibraryEntry& b) {
              return a.routine.name != b.routine.name ? a.routine.name < b.routine.name
                                                      : a.routine.id < b.routine.id;
            });
  return lib;
}

}  // namespace tandem::routines
