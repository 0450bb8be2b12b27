// tandem routines [--json] [--config FILE] [--state DIR]
//   What the box would offer: the routines of the shipped folder and of <state>/routines, with
//   every refused file and its reason.
// tandem routines make --out DIR [--exercise E]
//   Records the shipped routines from the virtual Kinect (firmware/routines/ holds the result).
// tandem routines show FILE
//   The header of one routine file, checked.

#include <cstdio>
#include <string>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/json.hpp"
#include "cli/state_options.hpp"
#include "core/routine_file.hpp"
#include "io/binary_file.hpp"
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
  if (json) {
    JsonWriter j;
    j.beginArray();
    for (const auto& e : lib.routines) {
      // One key and its value a line.
      // clang-format off
      j.beginObject()
          .key("name").value(e.routine.name)
          .key("id").value(e.routine.id)
          .key("version").value(static_cast<long long>(e.routine.version))
          .key("path").value(e.path.string())
          .key("frames").value(e.routine.frames.size())
          .key("hash").value(e.hash)
          .endObject();
      // clang-format on
    }
    j.endArray();
    std::printf("%s\n", j.str().c_str());
  } else {
    if (lib.routines.empty()) std::printf("no routines\n");
    for (const auto& e : lib.routines) {
      std::printf("%-28s %-16s v%-3u %5zu frames %5.1f s  %.12s  %s\n", e.routine.name.c_str(),
                  e.routine.id.c_str(), e.routine.version, e.routine.frames.size(),
                  e.routine.durationSeconds(), e.hash.c_str(), e.path.c_str());
    }
  }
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
    if (auto ok = io::writeFileAtomically(path, encodeRoutine(*r)); !ok) {
      std::fprintf(stderr, "tandem routines: %s\n", ok.error().message.c_str());
      return kExitFailure;
    }
    std::printf("%s: %zu frames, %s\n", path.c_str(), r->frames.size(), contentHash(*r).c_str());
  }
  return kExitOk;
}

int showFile(const std::string& path, bool json) {
  auto bytes = io::readBinaryFile(path, kMaxRoutineFileBytes);
  if (!bytes) {
    std::fprintf(stderr, "tandem routines: %s\n", bytes.error().message.c_str());
    return bytes.error().code == ErrorCode::NotFound ? kExitFailure : kExitBadInput;
  }
  auto r = decodeRoutine(*bytes);
  if (!r) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), r.error().message.c_str());
    return kExitBadInput;
  }
  if (json) {
    JsonWriter j;
    // One key and its value a line.
    // clang-format off
    j.beginObject()
        .key("id").value(r->id)
        .key("version").value(static_cast<long long>(r->version))
        .key("name").value(r->name)
        .key("description").value(r->description)
        .key("author").value(r->author)
        .key("recorded").value(r->recorded)
        .key("frames").value(r->frames.size())
        .key("seconds").value(r->durationSeconds())
        .key("hash").value(contentHash(*r))
        .key("steps").beginArray();
    // clang-format on
    for (const auto& s : r->steps) {
      // clang-format off
      j.beginObject()
          .key("first").value(static_cast<long long>(s.firstFrame))
          .key("last").value(static_cast<long long>(s.lastFrame))
          .key("caption").value(s.caption)
          .endObject();
      // clang-format on
    }
    j.endArray().endObject();
    std::printf("%s\n", j.str().c_str());
    return kExitOk;
  }
  std::printf("%s (%s, version %u): %zu frames, %.1f s, by %s, recorded %s\n%s\n", r->name.c_str(),
              r->id.c_str(), r->version, r->frames.size(), r->durationSeconds(), r->author.c_str(),
              r->recorded.c_str(), r->description.c_str());
  for (const auto& s : r->steps) {
    std::printf("  frames %u-%u: %s\n", s.firstFrame, s.lastFrame, s.caption.c_str());
  }
  std::printf("sha256 %s\n", contentHash(*r).c_str());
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
      line.subcommand("make", "records the six exercises (or one) from the virtual Kinect");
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
