// tandem record --out FILE --name N --source replay RECORDING | --source virtual --exercise E
//               [--start S] [--stop S]
//               [--mark S]... [--caption C]... [--id ID] [--version V] [--author A]
//               [--description D]
// Records an expert's routine (SPEC §9) from a replayed skeleton recording, or from the virtual
// expert (--source virtual: the virtual Kinect's canonical person, front sensor, skeleton level;
// for a laptop or a box without a Kinect, and for tests): trimmed by start
// and stop, steps begun at each mark (the next button's presses, seconds from the recording's
// start), in the expert's body frame, saved as a routine file. A routine recorded on the box is
// trusted on that box only: to bring it to another box, sign it (`tandem sign`).

#include <array>
#include <cstdio>
#include <filesystem>

#include "cli/args.hpp"
#include "cli/command.hpp"
#include "cli/data_options.hpp"
#include "cli/recording_input.hpp"
#include "core/routine_file.hpp"
#include "io/atomic_file.hpp"
#include "loop/virtual_routine.hpp"
#include "record/routine_recorder.hpp"

namespace tandem::cli {
namespace {
constexpr std::string_view kUsage =
    "usage: tandem record --out FILE --name NAME --source replay RECORDING\n"
    "                     | --source virtual --exercise E [--seconds S]\n"
    "                     [--start S] [--stop S] [--mark S]... [--caption TEXT]...\n"
    "                     [--id ID] [--version V] [--author A] [--description D]\n"
    "RECORDING: a skeleton file (tandem CSV or Kinect SDK text) of the expert, one sensor.\n"
    "virtual: the virtual expert doing E (bar-curl, marching, ...) for S seconds (one rep).\n"
    "--start/--stop trim the take (seconds from its first frame); each --mark begins a step\n"
    "there, captioned by the --caption of the same rank. The expert stands still for the\n"
    "first second (the body frame is taken from it).\n";

Result<std::int64_t> seconds(const Args& a, std::string_view key, std::int64_t t0,
                             std::int64_t fallback) {
  auto v = a.value(key);
  if (!v) return fallback;
  auto s = parseNumber(*v, "--" + std::string(key));
  if (!s) return std::unexpected(s.error());
  return t0 + static_cast<std::int64_t>(*s * 1e6);
}
}  // namespace

int runRecord(std::span<const std::string_view> argv) {
  static constexpr std::array<std::string_view, 14> kValues = {
      "out",     "name", "source",  "start",  "stop",        "mark",     "caption",
      "id",      "version", "author", "description", "format", "exercise", "seconds"};
  static constexpr std::array<std::string_view, 1> kFlags = {"help"};
  auto args = Args::parse(argv, kValues, kFlags);
  if (args && args->flag("help")) {
    std::fputs(kUsage.data(), stdout);
    return kExitOk;
  }
  const bool isVirtual = args && args->value("source").value_or("") == "virtual";
  if (!args || !args->value("out") || !args->value("name") ||
      (isVirtual ? !args->value("exercise") || !args->positionals().empty()
            : args->value("source").value_or("") != "replay" || args->positionals().size() != 1)) {
    complain("record", !args ? args.error().message
                       : !isVirtual && args->value("source").value_or("replay") != "replay"
                           ? "--source is replay RECORDING or virtual --exercise E; live "
                             "takes are the kiosk's technician mode"
                           : "--out FILE, --name NAME and --source replay RECORDING (or "
                             "virtual --exercise E) are needed");
    std::fputs(kUsage.data(), stderr);
    return kExitBadInput;
  }
  const auto exercise = virt::exerciseByName(args->value("exercise").value_or(""));
  if (isVirtual && !exercise) {
    complain("record", "unknown exercise '" + *args->value("exercise") + "'");
    return kExitBadInput;
  }
  auto secs = parseNumber(args->value("seconds").value_or("0"), "--seconds");
  if (!secs) {
    complain("record", secs.error().message);
    return kExitBadInput;
  }
  auto frames = isVirtual ? loop::virtualTake(*exercise, *secs)
                          : loadRecording(args->positionals()[0], std::nullopt);
  if (!frames) {
    complain("record", frames.error().message);
    return kExitBadInput;
  }
  if (frames->empty()) {
    complain("record", "the recording holds no frame");
    return kExitBadInput;
  }
  const std::int64_t t0 = frames->front().timestampUs;
  auto start = seconds(*args, "start", t0, t0);
  auto stop = seconds(*args, "stop", t0, frames->back().timestampUs);
  if (!start || !stop) {
    complain("record", (!start ? start.error() : stop.error()).message);
    return kExitBadInput;
  }
  record::RoutineRecorder rec;
  if (auto c = rec.configure(kMaxRoutineFrames); !c) {
    complain("record", c.error().message);
    return kExitFailure;
  }
  std::vector<std::int64_t> marks;
  for (const std::string& m : args->values("mark")) {
    auto s = parseNumber(m, "--mark");
    if (!s) {
      complain("record", s.error().message);
      return kExitBadInput;
    }
    marks.push_back(t0 + static_cast<std::int64_t>(*s * 1e6));
  }
  // The take as the loop would feed it: start, frames with the marks as they come, stop.
  rec.start(*start);
  std::size_t nextMark = 0;
  for (const Skeleton& f : *frames) {
    while (nextMark < marks.size() && marks[nextMark] <= f.timestampUs)
      rec.markStep(marks[nextMark++]);
    rec.push(f);
  }
  rec.stop(*stop);
  record::RoutineInfo info;
  info.name = *args->value("name");
  info.id = args->value("id").value_or("");
  info.author = args->value("author").value_or("technician");
  info.description = args->value("description").value_or("");
  info.captions = args->values("caption");
  if (auto v = args->value("version")) {
    auto n = parseNumber(*v, "--version");
    if (!n || *n < 1 || *n > 1e9 || *n != static_cast<double>(static_cast<std::uint32_t>(*n))) {
      complain("record", "--version must be a whole number >= 1");
      return kExitBadInput;
    }
    info.version = static_cast<std::uint32_t>(*n);
  }
  auto routine = rec.finish(info);
  if (!routine) {
    complain("record", routine.error().message);
    return kExitBadInput;
  }
  const std::filesystem::path out(*args->value("out"));
  auto dir = io::DirFd::open(out.has_parent_path() ? out.parent_path().string() : ".");
  if (!dir) {
    complain("record", dir.error().message);
    return kExitFailure;
  }
  if (auto w = io::writeFileAtomically(*dir, out.filename().string(), encodeRoutine(*routine));
      !w) {
    complain("record", w.error().message);
    return kExitFailure;
  }
  std::printf("recorded %s (id %s, version %u): %zu frames, %.1f s, %zu steps -> %s\n",
              routine->name.c_str(), routine->id.c_str(), routine->version, routine->frames.size(),
              routine->durationSeconds(), routine->steps.size(), out.c_str());
  return kExitOk;
}

}  // namespace tandem::cli
