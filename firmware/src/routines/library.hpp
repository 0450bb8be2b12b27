#pragma once
// The routine library (SPEC §9): every *.routine file of the shipped folder
// (/usr/share/tandem/routines) and of the box's own (<state>/routines, where imports and
// recordings go). A file that does not decode is refused with its reason and the others still
// serve. When two files carry the same routine id, the higher routine version serves (the box's
// own folder wins a tie); the other is listed as shadowed.
// \context Loaded at start and after an import, off the frame loop (it reads files, allocates).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/routine.hpp"

namespace tandem::routines {

inline constexpr const char* kRoutineExtension = ".routine";

struct LibraryEntry {
  std::filesystem::path path;
  std::string hash;  // contentHash(routine)
  Routine routine;
};

struct LibraryProblem {
  std::filesystem::path path;
  std::string reason;
};

struct Library {
  std::vector<LibraryEntry> routines;    // ordered by name, then id
  std::vector<LibraryProblem> refused;   // files that did not decode, with the reason
  std::vector<LibraryProblem> shadowed;  // valid files replaced by another version of their id

  const LibraryEntry* find(std::string_view id) const;
  std::size_t longestFrames() const;  // for sizing the loop's buffers
};

// The folders in the order read: the shipped folder, then <stateDir>/routines. A missing folder
// is no error (a box with no imports yet).
std::vector<std::filesystem::path> libraryFolders(const std::string& shippedDir,
                                                  const std::string& stateDir);

Library loadLibrary(const std::vector<std::filesystem::path>& folders);

}  // namespace tandem::routines
