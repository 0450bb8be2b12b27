// tandem unseal --secret KEY [--out DIR] FILE...
// Opens sealed session reports (`tandem export` with [export] recipients) on the clinic's
// computer with the secret key of one recipient (`tandem keygen`), and writes each as a CSV under
// its own name into DIR (an existing file is not overwritten).

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bundle/keys.hpp"
#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/data_options.hpp"
#include "io/atomic_file.hpp"
#include "io/binary_file.hpp"
#include "store/report_seal.hpp"

namespace tandem::cli {

int runUnseal(std::span<const std::string_view> argv) {
  CommandLine line("unseal", "Sealed session reports back to CSV, with the clinic's secret key.");
  std::string secretPath;
  std::optional<std::string> out;
  std::vector<std::string> files;
  line.requiredValue("secret", "KEY", secretPath,
                     "the secret key whose public half is in the box's [export] recipients")
      .value("out", "DIR", out, "where the CSV files go (default: the current folder)")
      .positionals("FILE", files, "report-NNN.sealed files from the stick");
  if (auto exit = line.parse(argv)) return *exit;
  if (files.empty()) return line.usageError("name at least one sealed report FILE");
  auto secret = bundle::loadSecretKey(secretPath);
  if (!secret) {
    complain("unseal", secret.error().message);
    return kExitBadInput;
  }
  const std::string folder = out.value_or(".");
  auto dir = io::DirFd::open(folder, true);
  if (!dir) {
    complain("unseal", dir.error().message);
    return kExitFailure;
  }
  int status = kExitOk;
  for (const std::string& file : files) {
    auto bytes = io::readBinaryFile(file, std::size_t{256} << 20);
    if (!bytes) {
      complain("unseal", bytes.error().message);
      status = kExitFailure;
      continue;
    }
    const std::string_view sealed(reinterpret_cast<const char*>(bytes->data()), bytes->size());
    auto report = store::unsealReport(sealed, *secret);
    if (!report) {
      complain("unseal", file + ": " + report.error().message);
      status = kExitFailure;
      continue;
    }
    // Its own name, as a plain file name in DIR (the name came from the box, sealed).
    const std::string name = std::filesystem::path(report->name).filename().string();
    if (name.empty() || name == "." || name == "..") {
      complain("unseal", file + ": the report's name is not a file name");
      status = kExitFailure;
      continue;
    }
    std::error_code ec;
    if (std::filesystem::exists(std::filesystem::path(folder) / name, ec)) {
      complain("unseal", folder + "/" + name + " exists; not overwritten");
      status = kExitFailure;
      continue;
    }
    if (auto w = io::writeFileAtomically(*dir, name, report->text); !w) {
      complain("unseal", w.error().message);
      status = kExitFailure;
      continue;
    }
    std::printf("%s -> %s/%s\n", file.c_str(), folder.c_str(), name.c_str());
  }
  return status;
}

}  // namespace tandem::cli
