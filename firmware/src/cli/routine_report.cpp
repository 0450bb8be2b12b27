#include "cli/routine_report.hpp"

#include <cstdio>

#include "cli/json.hpp"
#include "core/routine_file.hpp"
#include "io/sha256.hpp"

namespace tandem::cli {

void printLibrary(const routines::Library& lib, bool json) {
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
}

void printRoutine(const Routine& r, bool json) {
  if (json) {
    JsonWriter j;
    // One key and its value a line.
    // clang-format off
    j.beginObject()
        .key("id").value(r.id)
        .key("version").value(static_cast<long long>(r.version))
        .key("name").value(r.name)
        .key("description").value(r.description)
        .key("author").value(r.author)
        .key("recorded").value(r.recorded)
        .key("frames").value(r.frames.size())
        .key("seconds").value(r.durationSeconds())
        .key("hash").value(contentHash(r, io::sha256Hex))
        .key("format").value(static_cast<long long>(r.formatVersion))
        .key("tracker_live_floor_frames").value(r.trackerLiveFloor.size())
        .key("steps").beginArray();
    // clang-format on
    for (const auto& s : r.steps) {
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
    return;
  }
  std::printf("%s (%s, version %u): %zu frames, %.1f s, by %s, recorded %s\n%s\n", r.name.c_str(),
              r.id.c_str(), r.version, r.frames.size(), r.durationSeconds(), r.author.c_str(),
              r.recorded.c_str(), r.description.c_str());
  for (const auto& s : r.steps) {
    std::printf("  frames %u-%u: %s\n", s.firstFrame, s.lastFrame, s.caption.c_str());
  }
  std::printf("sha256 %s\n", contentHash(r, io::sha256Hex).c_str());
}

}  // namespace tandem::cli
