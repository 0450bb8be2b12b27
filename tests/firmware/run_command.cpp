#include "run_command.hpp"

#include <cstdio>
#include <filesystem>

#include <sys/wait.h>
#include <unistd.h>

namespace tandem::test {

CommandResult runTandem(const std::string& args, const std::string& stdinText) {
  const std::string dir = scratchDir("cmd").string();
  writeFile(dir + "/in", stdinText);
  const std::string cmd = std::string(TANDEM_BINARY) + " " + args + " <" + dir + "/in >" + dir +
                          "/out 2>" + dir + "/err";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(dir + "/out");
  r.err = readFile(dir + "/err");
  std::filesystem::remove_all(dir);
  return r;
}

bool tandemIsEmulated() { return std::string(TANDEM_BINARY).find("qemu") != std::string::npos; }

}  // namespace tandem::test
