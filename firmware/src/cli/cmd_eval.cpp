// tandem eval SUBCOMMAND ...: the evaluations of SPEC §13, one sub-command per file
// (cmd_eval_<name>.cpp), registered below with one line each.

#include <array>
#include <cstdio>

#include "cli/command.hpp"

namespace tandem::cli {

int runEvalGrading(std::span<const std::string_view> args);
int runEvalTracking(std::span<const std::string_view> args);

namespace {

// One line per evaluation.
constexpr std::array kEvaluations = {
    Command{"grading", "session costs, AUC and worst limbs of virtual (or labelled real) people",
            runEvalGrading},
    Command{"tracking", "body tracking against the virtual Kinect's truth, one sensor or two",
            runEvalTracking},
};

void usage(std::FILE* out) {
  std::fprintf(out, "usage: tandem eval NAME [options]   (tandem eval NAME --help)\n");
  for (const Command& c : kEvaluations) {
    std::fprintf(out, "  %-10.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  }
}

}  // namespace

int runEval(std::span<const std::string_view> args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    usage(args.empty() ? stderr : stdout);
    return args.empty() ? kExitBadInput : kExitOk;
  }
  for (const Command& c : kEvaluations) {
    if (c.name == args[0]) return c.run(args.subspan(1));
  }
  std::fprintf(stderr, "tandem eval: unknown evaluation '%.*s'\n", static_cast<int>(args[0].size()),
               args[0].data());
  usage(stderr);
  return kExitBadInput;
}

}  // namespace tandem::cli
