// tandem users list|add NAME|rename OLD NEW [--json] [--state DIR] [--config FILE]
// The profiles a kiosk offers on its idle screen (SPEC §0, §8), for the technician.

#include <cstdio>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/data_options.hpp"
#include "cli/json.hpp"
#include "store/session_db.hpp"

namespace tandem::cli {
namespace {

void printProfiles(const std::vector<store::Profile>& profiles, bool json) {
  if (json) {
    JsonWriter j;
    j.beginArray();
    for (const auto& p : profiles)
      j.beginObject().key("id").value(p.id).key("name").value(p.name).endObject();
    j.endArray();
    std::printf("%s\n", j.str().c_str());
    return;
  }
  for (const auto& p : profiles)
    std::printf("%lld\t%s\n", static_cast<long long>(p.id), p.name.c_str());
}

}  // namespace

int runUsers(std::span<const std::string_view> argv) {
  CommandLine line("users", "The kiosk's profiles: list, add or rename.");
  bool json = false;
  StateArgs state;
  line.flag("json", json, "print the profiles (or the one added) as JSON");
  addStateOptions(line, state);
  line.notes(
      "Each sub-command also takes the options above. The guest profile always exists and\n"
      "keeps its name; names are 1..40 printable bytes.");
  std::string name, oldName, newName;
  CommandLine& list = line.subcommand("list", "the profiles, id and name");
  CommandLine& add = line.subcommand("add", "a new profile");
  add.requiredPositional("NAME", name, "its name");
  CommandLine& rename = line.subcommand("rename", "a profile's new name");
  rename.requiredPositional("OLD", oldName, "its name now")
      .requiredPositional("NEW", newName, "its new name");
  line.requireSubcommand();
  if (auto exit = line.parse(argv)) return *exit;
  const std::string verb = list.given() ? "list" : add.given() ? "add" : "rename";
  auto opts = loadStateOptions(state);
  if (!opts) {
    complain("users", opts.error().message);
    return kExitBadInput;
  }
  const std::string& stateDir = opts->config.paths.stateDir;
  auto db = store::SessionDb::open(
      store::sessionDbPath(stateDir),
      verb == "list" ? store::SessionDb::Mode::ReadWrite : store::SessionDb::Mode::ReadWrite);
  if (!db) {
    complain("users", db.error().message);
    return kExitFailure;
  }
  if (verb == "add") {
    auto p = db->addProfile(name);
    if (!p) {
      complain("users", p.error().message);
      return p.error().code == ErrorCode::InvalidArgument ? kExitBadInput : kExitFailure;
    }
    if (json) {
      JsonWriter j;
      j.beginObject().key("id").value(p->id).key("name").value(p->name).endObject();
      std::printf("%s\n", j.str().c_str());
    } else {
      std::printf("added %s (profile %lld)\n", p->name.c_str(), static_cast<long long>(p->id));
    }
    return kExitOk;
  }
  if (verb == "rename") {
    if (auto r = db->renameProfile(oldName, newName); !r) {
      complain("users", r.error().message);
      return r.error().code == ErrorCode::Io ? kExitFailure : kExitBadInput;
    }
    if (!json) std::printf("renamed %s to %s\n", oldName.c_str(), newName.c_str());
  }
  auto profiles = db->profiles();
  if (!profiles) {
    complain("users", profiles.error().message);
    return kExitFailure;
  }
  if (verb == "list" || json) printProfiles(*profiles, json);
  return kExitOk;
}

}  // namespace tandem::cli
