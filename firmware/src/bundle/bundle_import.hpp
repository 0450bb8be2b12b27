#pragma once
// Installing routines from a technician's USB stick (SPEC §9, §12). The stick's tandem/routines
// folder holds one signed bundle (manifest.hpp). Everything is checked before anything is
// written, and one problem refuses the whole bundle, so a hostile stick changes nothing:
//   the folders and every file are opened with openat(O_NOFOLLOW | O_NONBLOCK) and fstat'ed:
//   symlinks, device nodes, FIFOs, sockets and sub-folders are refused, never followed or read;
//   at most kMaxBundleRoutines + 2 entries; manifest and signature present and within limits;
//   the manifest's key is a trusted one and the signature over the manifest verifies;
//   every listed file exists, is exactly the listed size (truncated or grown: refused), within
//   the routine size limit, with the listed SHA-256, decodes as a valid routine (the routine
//   check) whose version is the listed one, and is no downgrade of the installed routine of the
//   same id; no routine id twice; no file in the folder that the manifest does not list.
// Then each routine is installed as <routines>/<id>.routine (temporary file, fsync, rename, fsync
// the folder). Nothing on the stick is executed; its bytes are only hashed and decoded.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "bundle/keys.hpp"
#include "core/result.hpp"

namespace tandem::bundle {

// What the import needs to know of a valid routine file.
struct RoutineFacts {
  std::string id;  // installs as <id>.routine
  std::uint32_t version = 0;
};
// Decodes and validates a routine file's bytes (the routine codec).
using RoutineCheck = std::function<Result<RoutineFacts>(std::span<const std::byte>)>;

struct Refusal {
  std::string file;    // the entry on the stick ("manifest", "manifest.sig", a routine file)
  std::string reason;  // what a technician reads on the screen and in the journal
};

struct ImportReport {
  std::vector<std::string> installed;  // routine ids
  std::vector<Refusal> refused;
  bool ok() const { return refused.empty(); }
};

struct ImportOptions {
  std::vector<PublicKeyBytes> trustedKeys;
  RoutineCheck check;
  std::string routinesDir;                    // <state>/routines, created when missing
  std::vector<std::string> otherRoutineDirs;  // also consulted for downgrades (the shipped folder)
  std::uint64_t maxRoutineBytes = 0;          // per routine file
  std::string routineExtension = ".routine";
};

inline constexpr std::string_view kStickRoutinesFolder = "tandem/routines";

// stick: the stick's mount point (or any folder holding tandem/routines).
ImportReport importBundle(const std::string& stick, const ImportOptions& options);

// The installed version of each routine id in a library folder (files that do not decode are
// skipped: they do not serve, so they cannot be downgraded).
Result<std::uint32_t> installedVersion(const std::string& dir, const std::string& id,
                                       const ImportOptions& options);

}  // namespace tandem::bundle
