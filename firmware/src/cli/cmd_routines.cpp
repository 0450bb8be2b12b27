// tandem routines [--json] [--config FILE] [--state DIR]
//   What the box would offer: the routines of the shipped folder and of <state>/routines, with
//   every refused file and its reason.
// tandem routines make --out DIR [--exercise E]
//   Records the shipped routines from the virtual Kinect (firmware/routines/ holds the result),
//   each with its tracker's floor, per session and per frame: the routine's own performer seen
//   through the box's depth sensors and body tracker, graded against it (demo/tracker_floor.hpp).
// tandem routines show FILE
//   The header of one routine file, checked.

#include <cstdio>
#include <string>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/routine_report.hpp"
#include "cli/state_options.hpp"
#include "core/routine_file.hpp"
#include "demo/tracker_floor.hpp"
#include "io/binary_file.hpp"
#include "io/sha256.hpp"
#include "routines/library.hpp"
#include "routines/shipped_routines.hpp"

namespace tandem::cli {
namespace {

int list(const StateArgs& state, bool json) {
  auto opts = loadStateOptions(state);
  if (!opts) {
    std::fprintf(stderr, "tandem routines: %s\n", opts.error().message.c_str());
    return kExitBadInput;
  }
  const auto lib = routines::loadLibrary(
      routines::libraryFolders(opts->config.paths.routinesDir, opts->config.paths.stateDir));
  for (const auto& p : lib.refused) {
    std::fprintf(stderr, "refused %s: %s\n", p.path.c_str(), p.reason.c_str());
  }
  for (const auto& p : lib.shadowed) {
    std::fprintf(stderr, "not offered %s: %s\n", p.path.c_str(), p.reason.c_str());
  }
  printLibrary(lib, json);
  return lib.refused.empty() ? kExitOk : kExitFailure;
}

int makeShipped(const CommandLine& line, const std::string& out,
                const std::optional<std::string>& exercise) {
  std::vector<virt::Exercise> which(virt::kExercises.begin(), virt::kExercises.end());
  if (auto& e = exercise) {
    auto ex = virt::exerciseByName(*e);
    if (!ex) return line.usageError("unknown exercise '" + *e + "'");
    which = {*ex};
  }
  if (auto ok = io::makeFolders(out); !ok) {
    std::fprintf(stderr, "tandem routines: %s\n", ok.error().message.c_str());
    return kExitFailure;
  }
  for (virt::Exercise e : which) {
    auto r = routines::makeShippedRoutine(e);
    if (!r) {
      std::fprintf(stderr, "tandem routines: %s\n", r.error().message.c_str());
      return kExitFailure;
    }
    const std::string path = out + "/" + r->id + routines::kRoutineExtension;
    if (auto ok = io::writeFileAtomically(path, encodeRoutine(*r, io::sha256Hex)); !ok) {
      std::fprintf(stderr, "tandem routines: %s\n", ok.error().message.c_str());
      return kExitFailure;
    }
    // The floor is graded against the file as written, then written into it.
    auto floor = demo::measureTrackerFloor(path, e, nullptr);
    if (!floor) {
      std::fprintf(stderr, "tandem routines: %s: tracker floor: %s\n", r->id.c_str(),
                   floor.error().message.c_str());
      return kExitFailure;
    }
    r->trackerFloor = floor->session;
    r->trackerLiveFloor = std::move(floor->live);
    if (auto ok = validateRoutine(*r); !ok) {
      std::fprintf(stderr, "tandem routines: %s: %s\n", r->id.c_str(), ok.error().message.c_str());
      return kExitFailure;
    }
    if (auto ok = io::writeFileAtomically(path, encodeRoutine(*r, io::sha256Hex)); !ok) {
      std::fprintf(stderr, "tandem routines: %s\n", ok.error().message.c_str());
      return kExitFailure;
    }
    std::printf("%s: %zu frames, %s\n", path.c_str(), r->frames.size(), contentHash(*r, io::sha256Hex).c_str());
  }
  return kExitOk;
}

int showFile(const std::string& path, bool json) {
  auto bytes = io::readBinaryFile(path, kMaxRoutineFileBytes);
  if (!bytes) {
    std::fprintf(stderr, "tandem routines: %s\n", bytes.error().message.c_str());
    return bytes.error().code == ErrorCode::NotFound ? kExitFailure : kExitBadInput;
  }
  auto r = decodeRoutine(*bytes, io::sha256Hex);
  if (!r) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), r.error().message.c_str());
    return kExitBadInput;
  }
  printRoutine(*r, json);
  return kExitOk;
}

}  // namespace

int runRoutines(std::span<const std::string_view> argv) {
  CommandLine line("routines", "The routine library: what the box offers, shipped routines made.");
  bool json = false;
  StateArgs state;
  line.flag("json", json,
            "print [{\"name\", \"id\", \"version\", \"path\", \"frames\", \"hash\"}]");
  addStateOptions(line, state);
  line.notes(
      "Lists the routines the box offers (the shipped folder, then <state>/routines), each with\n"
      "its frames and content hash; files that do not decode are listed with the reason.");
  std::string out, file;
  std::optional<std::string> exercise;
  CommandLine& make =
      line.subcommand("make",
                      "records the six exercises (or one) from the virtual Kinect, with the "
                      "tracker's floor (a depth session of the expert each: minutes)");
  make.requiredValue("out", "DIR", out, "the folder for the routine files")
      .value("exercise", "E", exercise, "only this exercise");
  CommandLine& show = line.subcommand("show", "the header of one routine file, checked");
  show.requiredPositional("FILE", file, "the routine file");
  if (auto exit = line.parse(argv)) return *exit;
  if (make.given()) return makeShipped(line, out, exercise);
  if (show.given()) return showFile(file, json);
  return list(state, json);
}

}  // namespace tandem::cli
