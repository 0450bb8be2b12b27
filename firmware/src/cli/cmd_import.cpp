// tandem import --from STICK [--json] [--trusted-key FILE]... [--state DIR] [--config FILE]
// What a stick's arrival does (SPEC §9, §12): the signed bundle in STICK/tandem/routines is
// checked whole, then installed into <state>/routines, or refused with the reasons.

#include <array>
#include <cstdio>

#include "bundle/routine_check.hpp"
#include "cli/args.hpp"
#include "cli/command.hpp"
#include "cli/json.hpp"
#include "cli/data_options.hpp"

namespace tandem::cli {
namespace {
constexpr std::string_view kUsage =
    "usage: tandem import --from STICK [--json] [--trusted-key FILE]... [--state DIR]\n"
    "                     [--config FILE] [--shipped DIR]\n"
    "Installs the routines of the signed bundle in STICK/tandem/routines when every check passes\n"
    "(a trusted key's signature, sizes, hashes, valid routines, no downgrade, no link, device or\n"
    "FIFO); otherwise installs nothing. Prints {\"installed\": [ids], \"refused\": [{\"file\",\n"
    "\"reason\"}]} with --json. Exit 0 only when nothing was refused.\n";
}  // namespace

int runImport(std::span<const std::string_view> argv) {
  static constexpr std::array<std::string_view, 5> kValues = {"from", "trusted-key", "state",
                                                              "config", "shipped"};
  static constexpr std::array<std::string_view, 2> kFlags = {"json", "help"};
  auto args = Args::parse(argv, kValues, kFlags);
  if (args && args->flag("help")) {
    std::fputs(kUsage.data(), stdout);
    return kExitOk;
  }
  if (!args || !args->value("from") || !args->positionals().empty()) {
    complain("import", args ? "--from STICK is needed" : args.error().message);
    std::fputs(kUsage.data(), stderr);
    return kExitBadInput;
  }
  auto opts = loadStateOptions(*args);
  if (!opts) {
    complain("import", opts.error().message);
    return kExitBadInput;
  }
  const std::string& stateDir = opts->config.paths.stateDir;
  auto keys = trustedKeys(*args, *opts);
  if (!keys) {
    complain("import", keys.error().message);
    return kExitBadInput;
  }
  const bundle::ImportOptions options = bundle::boxImportOptions(
      stateDir, args->value("shipped").value_or(opts->config.paths.routinesDir),
      std::move(*keys));
  const bundle::ImportReport r = bundle::importBundle(*args->value("from"), options);
  // The journal's lines (stderr under systemd), whatever the output format.
  for (const auto& id : r.installed)
    std::fprintf(stderr, "tandem import: installed %s\n", id.c_str());
  for (const auto& x : r.refused) {
    std::fprintf(stderr, "tandem import: refused %s: %s\n", x.file.c_str(), x.reason.c_str());
  }
  if (args->flag("json")) {
    JsonWriter j;
    j.beginObject().key("installed").beginArray();
    for (const auto& id : r.installed) j.value(id);
    j.endArray().key("refused").beginArray();
    for (const auto& x : r.refused) {
      j.beginObject().key("file").value(x.file).key("reason").value(x.reason).endObject();
    }
    j.endArray().endObject();
    std::printf("%s\n", j.str().c_str());
  } else if (r.ok()) {
    std::printf("installed %zu routine(s)\n", r.installed.size());
  } else {
    std::printf("nothing installed: %zu problem(s), see above\n", r.refused.size());
  }
  return r.ok() ? kExitOk : kExitFailure;
}

}  // namespace tandem::cli
