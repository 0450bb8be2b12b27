// tandem: the firmware's single binary. `tandem COMMAND [ARGS]`; `tandem --help` lists the
// commands, `tandem COMMAND --help` explains one.

#include <string_view>
#include <vector>

#include "cli/dispatch.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  return tandem::cli::dispatch("tandem", tandem::cli::commands(), args);
}
