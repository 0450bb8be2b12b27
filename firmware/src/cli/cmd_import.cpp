// tandem import --from STICK [--json] [--trusted-key FILE]... [--state DIR] [--config FILE]
// What a stick's arrival does (SPEC §9, §12): the signed bundle in STICK/tandem/routines is
// checked whole, then installed into <state>/routines, or refused with the reasons.

#include <cstdio>

#include "bundle/routine_check.hpp"
#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/data_options.hpp"
#include "cli/json.hpp"

namespace tandem::cli {

int runImport(std::span<const std::string_view> argv) {
  CommandLine line("import", "Installs the signed routines of a stick.");
  std::string from;
  std::vector<std::string> keyFiles;
  std::optional<std::string> shipped;
  bool json = false;
  StateArgs state;
  line.requiredValue("from", "STICK", from, "the stick's mount point (its tandem/routines)")
      .values("trusted-key", "FILE", keyFiles,
              "a public key trusted beside the configuration's import.trusted_keys")
      .value(
          "shipped", "DIR", shipped,
          "the shipped routines, against which downgrades are refused (default paths.routines_dir)")
      .flag("json", json, "print {\"installed\": [ids], \"refused\": [{\"file\", \"reason\"}]}");
  addStateOptions(line, state);
  line.notes(
      "Installs the routines of the signed bundle in STICK/tandem/routines when every check "
      "passes\n"
      "(a trusted key's signature, sizes, hashes, valid routines, no downgrade, no link, device "
      "or\n"
      "FIFO); otherwise installs nothing. Exit 0 only when nothing was refused.");
  if (auto exit = line.parse(argv)) return *exit;
  auto opts = loadStateOptions(state);
  if (!opts) {
    complain("import", opts.error().message);
    return kExitBadInput;
  }
  const std::string& stateDir = opts->config.paths.stateDir;
  auto keys = trustedKeys(keyFiles, *opts);
  if (!keys) {
    complain("import", keys.error().message);
    return kExitBadInput;
  }
  const bundle::ImportOptions options = bundle::boxImportOptions(
      stateDir, shipped.value_or(opts->config.paths.routinesDir), std::move(*keys));
  const bundle::ImportReport r = bundle::importBundle(from, options);
  // The journal's lines (stderr under systemd), whatever the output format.
  for (const auto& id : r.installed)
    std::fprintf(stderr, "tandem import: installed %s\n", id.c_str());
  for (const auto& x : r.refused) {
    std::fprintf(stderr, "tandem import: refused %s: %s\n", x.file.c_str(), x.reason.c_str());
  }
  if (json) {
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
