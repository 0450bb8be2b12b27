// tandem export --to DIR [--json] [--state DIR] [--config FILE]
// Session reports for a technician (SPEC §8): one CSV per profile and routine, one row per
// session, and a README; written atomically, the target synced before "done".

#include <cstdio>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/data_options.hpp"
#include "cli/json.hpp"
#include "store/report_export.hpp"

namespace tandem::cli {

int runExport(std::span<const std::string_view> argv) {
  CommandLine line("export", "Session reports as CSV into a folder (a stick).");
  std::string to;
  bool json = false;
  StateArgs state;
  line.requiredValue("to", "DIR", to, "the folder (created when missing; its parent must exist)")
      .flag("json", json, "print {\"to\", \"sessions\", \"files\", \"synced\"}");
  addStateOptions(line, state);
  line.notes(
      "Writes one CSV per profile and routine (one row per session) and README.txt into DIR,\n"
      "then syncs DIR's file system: when it says done, the stick may be removed.");
  if (auto exit = line.parse(argv)) return *exit;
  auto opts = loadStateOptions(state);
  if (!opts) {
    complain("export", opts.error().message);
    return kExitBadInput;
  }
  const std::string& stateDir = opts->config.paths.stateDir;
  auto db =
      store::SessionDb::open(store::sessionDbPath(stateDir), store::SessionDb::Mode::ReadOnly);
  if (!db) {
    complain("export", db.error().message);
    return kExitFailure;
  }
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
  if (json) {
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
