#pragma once
// Runs the built `tandem` binary as a person would, capturing its output and exit code (a test's
// files: test_files.hpp).

#include <string>

#include "test_files.hpp"

namespace tandem::test {

struct CommandResult {
  int exitCode = -1;
  std::string out;  // standard output
  std::string err;  // standard error
};

// args is appended to the binary's path as shell words; stdinText is fed to standard input.
CommandResult runTandem(const std::string& args, const std::string& stdinText = "");

// Whether the binary runs through an emulator (qemu-user, the arm64 build's tests), where a
// program's first frames take many times longer than natively.
bool tandemIsEmulated();

}  // namespace tandem::test
