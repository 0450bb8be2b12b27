#include "cli/dispatch.hpp"

#include <array>
#include <cstdio>

namespace tandem::cli {
namespace {

void printList(std::FILE* out, std::string_view path, std::span<const Command> list) {
  const int p = static_cast<int>(path.size());
  std::fprintf(out, "usage: %.*s COMMAND [ARGS]   (%.*s COMMAND --help)\n\ncommands:\n", p,
               path.data(), p, path.data());
  for (const Command& c : list) {
    std::fprintf(out, "  %-10.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  }
}

const Command* find(std::span<const Command> list, std::string_view name) {
  for (const Command& c : list) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

}  // namespace

int dispatch(std::string_view path, std::span<const Command> list,
             std::span<const std::string_view> args) {
  if (args.empty()) {
    printList(stderr, path, list);
    return kExitBadInput;
  }
  const std::string_view name = args[0];
  const bool help = name == "--help" || name == "-h" || name == "help";
  if (help && args.size() == 1) {
    printList(stdout, path, list);
    return kExitOk;
  }
  // `help NAME` is `NAME --help`.
  const std::string_view wanted = help ? args[1] : name;
  if (const Command* c = find(list, wanted)) {
    static constexpr std::array<std::string_view, 1> kHelp = {"--help"};
    return c->run(help ? std::span<const std::string_view>(kHelp) : args.subspan(1));
  }
  std::fprintf(stderr, "%.*s: unknown command '%.*s'\nRun '%.*s --help' for the commands.\n",
               static_cast<int>(path.size()), path.data(), static_cast<int>(wanted.size()),
               wanted.data(), static_cast<int>(path.size()), path.data());
  return kExitBadInput;
}

}  // namespace tandem::cli
