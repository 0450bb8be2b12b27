// tandem users list|add NAME|rename OLD NEW [--json] [--state DIR] [--config FILE]
// The profiles a kiosk offers on its idle screen (SPEC §0, §8), for the technician.

#include <array>
#include <cstdio>

#include "cli/args.hpp"
#include "cli/command.hpp"
#include "cli/json.hpp"
#include "cli/data_options.hpp"
#include "store/session_db.hpp"

namespace tandem::cli {
namespace {

constexpr std::string_view kUsage =
    "usage: tandem users list [--json]\n"
    "       tandem users add NAME\n"
    "       tandem users rename OLD NEW\n"
    "       (each also takes --state DIR, default /var/lib/tandem, and --config FILE)\n"
    "The guest profile always exists and keeps its name; names are 1..40 printable bytes.\n";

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
  static constexpr std::array<std::string_view, 2> kValues = {"state", "config"};
  static constexpr std::array<std::string_view, 2> kFlags = {"json", "help"};
  auto args = Args::parse(argv, kValues, kFlags);
  if (!args) {
    complain("users", args.error().message);
    std::fputs(kUsage.data(), stderr);
    return kExitBadInput;
  }
  if (args->flag("help")) {
    std::fputs(kUsage.data(), stdout);
    return kExitOk;
  }
  const auto& pos = args->positionals();
  const std::string verb = pos.empty() ? "" : pos[0];
  const bool known = (verb == "list" && pos.size() == 1) || (verb == "add" && pos.size() == 2) ||
                     (verb == "rename" && pos.size() == 3);
  if (!known) {
    complain("users", pos.empty() ? "say list, add NAME or rename OLD NEW"
                                  : "unknown or incomplete: " + verb);
    std::fputs(kUsage.data(), stderr);
    return kExitBadInput;
  }
  auto opts = loadStateOptions(*args);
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
    auto p = db->addProfile(pos[1]);
    if (!p) {
      complain("users", p.error().message);
      return p.error().code == ErrorCode::InvalidArgument ? kExitBadInput : kExitFailure;
    }
    if (args->flag("json")) {
      JsonWriter j;
      j.beginObject().key("id").value(p->id).key("name").value(p->name).endObject();
      std::printf("%s\n", j.str().c_str());
    } else {
      std::printf("added %s (profile %lld)\n", p->name.c_str(), static_cast<long long>(p->id));
    }
    return kExitOk;
  }
  if (verb == "rename") {
    if (auto r = db->renameProfile(pos[1], pos[2]); !r) {
      complain("users", r.error().message);
      return r.error().code == ErrorCode::Io ? kExitFailure : kExitBadInput;
    }
    if (!args->flag("json")) std::printf("renamed %s to %s\n", pos[1].c_str(), pos[2].c_str());
  }
  auto list = db->profiles();
  if (!list) {
    complain("users", list.error().message);
    return kExitFailure;
  }
  if (verb == "list" || args->flag("json")) printProfiles(*list, args->flag("json"));
  return kExitOk;
}

}  // namespace tandem::cli
