// tandem export --to DIR [--json] [--state DIR] [--config FILE]
// Session reports for a technician (SPEC §8): one CSV per profile and routine, one row per
// session, and a README; written atomically, the target synced before "done".

#include <array>
#include <cstdio>

#include "cli/args.hpp"
#include "cli/command.hpp"
#include "cli/json.hpp"
#include "cli/data_options.hpp"
#include "store/report_export.hpp"

namespace tandem::cli {
namespace {
constexpr std::string_view kUsage =
    "usage: tandem export --to DIR [--json] [--state DIR] [--config FILE]\n"
    "Writes one CSV per profile and routine (one row per session) and README.txt into DIR\n"
    "(created when missing; its parent, the stick, must exist), then syncs DIR's file system: when it says done, the stick may be\n"
    "removed.\n";
}  // namespace

int runExport(std::span<const std::string_view> argv) {
  static constexpr std::array<std::string_view, 3> kValues = {"to", "state", "config"};
  static constexpr std::array<std::string_view, 2> kFlags = {"json", "help"};
  auto args = Args::parse(argv, kValues, kFlags);
  if (!args || (!args->flag("help") && (!args->value("to") || !args->positionals().empty()))) {
    complain("export", args ? "--to DIR is needed (and nothing else)" : args.error().message);
    std::fputs(kUsage.data(), stderr);
    return kExitBadInput;
  }
  if (args->flag("help")) {
    std::fputs(kUsage.data(), stdout);
    return kExitOk;
  }
  auto opts = loadStateOptions(*args);
  if (!opts) {
    complain("export", opts.error().message);
    return kExitBadInput;
  }
  const std::string& stateDir = opts->config.paths.stateDir;
  auto db = store::SessionDb::open(store::sessionDbPath(stateDir),
                                   store::SessionDb::Mode::ReadOnly);
  if (!db) {
    complain("export", db.error().message);
    return kExitFailure;
  }
  const std::string to = *args->value("to");
  auto dir = io::DirFd::open(to, true);
  if (!dir) {
    complain("export", dir.error().message);
    return kExitFailure;
  }
  auto summary = store::exportReports(*db, *dir);
  if (!summary) {
    complain("export", summary.error().message);
    return kExitFailure;
  }
  if (args->flag("json")) {
    JsonWriter j;
    j.beginObject()
        .key("to")
        .value(to)
        .key("sessions")
        .value(summary->sessions)
        .key("files")
        .beginArray();
    for (const auto& f : summary->files) j.value(f);
    j.endArray().key("synced").value("yes").endObject();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "exported %zu sessions in %zu files to %s; synced: done, the stick may be removed\n",
        summary->sessions, summary->files.size(), to.c_str());
  }
  return kExitOk;
}

}  // namespace tandem::cli
