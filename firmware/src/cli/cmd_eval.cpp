// tandem eval SUBCOMMAND ...: the evaluations of SPEC §13, one sub-command per file
// (cmd_eval_<name>.cpp), registered below with one line each.

#include <array>

#include "cli/command.hpp"
#include "cli/dispatch.hpp"

namespace tandem::cli {

int runEvalGrading(std::span<const std::string_view> args);
int runEvalTracking(std::span<const std::string_view> args);
int runEvalReps(std::span<const std::string_view> args);

namespace {

// One line per evaluation.
constexpr std::array kEvaluations = {
    Command{"grading", "session costs, AUC and worst limbs of virtual (or labelled real) people",
            runEvalGrading},
    Command{"tracking", "body tracking against the virtual Kinect's truth, one sensor or two",
            runEvalTracking},
    Command{"reps", "repetitions and range of motion of virtual (or real, played in a row) people",
            runEvalReps},
};

}  // namespace

int runEval(std::span<const std::string_view> args) {
  return dispatch("tandem eval", kEvaluations, args);
}

}  // namespace tandem::cli
