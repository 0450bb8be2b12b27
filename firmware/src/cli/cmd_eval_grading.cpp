// tandem eval grading [--json] [--plot FILE.png] [--recordings DIR [--subjects S]] [--people N]
// [--window W]
// Grading evaluation (SPEC §13 "Grading"; paper III-B), both methods on the same performances:
// virtual people or a labelled folder (eval/grading_groups.hpp), or the real sets of a folder
// holding ui-prmd/, irds/ or kimore/ (eval/real_sets.hpp, eval/real_grading.hpp).
// Per exercise: session costs, AUC, the limb named worst, and SPEC §7.1's test (every mistaken
// performance costs more than every correct one; correct: every limb Z >= 0.6 at the end and for
// >= 95 % of graded frames live; mistaken: the worst limb one that the mistake moves, Z < 0.3).
// Exit code 0 when the product method passes every check, 1 when it does not.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/grading_report.hpp"
#include "eval/grading_groups.hpp"
#include "eval/grading_plot.hpp"

namespace tandem::cli {
namespace {

namespace fs = std::filesystem;

int realSets(const fs::path& dir, const eval::SubjectSplit& split, std::size_t expertTakes,
             std::size_t window, bool json) {
  auto groups = eval::findRealSets(dir, expertTakes);
  if (!groups) {
    std::fprintf(stderr, "tandem eval grading: %s\n", groups.error().message.c_str());
    return groups.error().code == ErrorCode::NotFound || groups.error().code == ErrorCode::BadInput
               ? kExitBadInput
               : kExitFailure;
  }
  for (eval::RealSet s : {eval::RealSet::UiPrmd, eval::RealSet::Irds, eval::RealSet::Kimore}) {
    if (std::ranges::none_of(*groups, [&](const eval::RealGroup& g) { return g.set == s; })) {
      std::fprintf(stderr, "tandem eval grading: %.*s: not found in %s, skipped\n",
                   int(eval::realSetName(s).size()), eval::realSetName(s).data(),
                   dir.string().c_str());
    }
  }
  auto graded = eval::gradeRealGroups(*groups, split, window, !json);
  if (!graded) {
    std::fprintf(stderr, "tandem eval grading: %s\n", graded.error().message.c_str());
    return graded.error().code == ErrorCode::BadInput ? kExitBadInput : kExitFailure;
  }
  printRealGrading(eval::realFigures(*graded), *graded, split, json);
  return kExitOk;
}

}  // namespace

int runEvalGrading(std::span<const std::string_view> argv) {
  CommandLine line("eval grading",
                   "Session costs, AUC and worst limbs of virtual (or labelled real) people.");
  std::optional<std::string> plotPath, recordingsDir, exerciseText, subjectsText;
  std::optional<long long> people, window, takes;
  bool json = false;
  line.flag("json", json, "print JSON")
      .value("plot", "FILE.png", plotPath, "plot the session costs")
      .value("recordings", "DIR", recordingsDir,
             "real recordings instead of virtual people: DIR/correct/* and DIR/incorrect/* (the "
             "first correct file the expert), or a folder holding ui-prmd/, irds/ or kimore/")
      .value("subjects", "all|odd|even|LIST", subjectsText,
             "with ui-prmd/, irds/, kimore/: grade only every other subject of each set (odd: "
             "the 1st, 3rd, ...), or those named (e.g. s01,s03; default all)")
      .whole("takes", "K", takes,
             "with ui-prmd/, irds/, kimore/: the routine holds the first K correct repetitions "
             "(KIMORE: the first K experts' recordings), each take graded against the nearest "
             "(1-5, default 1)",
             1, 5)
      .whole("people", "N", people, "virtual people per exercise, 2-12 (default 5)", 2, 12)
      .whole("window", "W", window, "the DTW band in expert frames (default 0: full width)", 0,
             100000)
      .value("exercise", "NAME", exerciseText, "only this exercise")
      .notes("Exit 0 when the product grading passes every check, 1 when not, 2 on bad input.");
  if (auto exit = line.parse(argv)) return *exit;
  const auto band = static_cast<std::size_t>(window.value_or(0));
  std::optional<virt::Exercise> only;
  if (auto& e = exerciseText) {
    only = virt::exerciseByName(*e);
    if (!only) return line.usageError("unknown exercise '" + *e + "'");
  }
  if (recordingsDir && !eval::isLabelledFolder(*recordingsDir) &&
      fs::is_directory(*recordingsDir)) {
    auto split = eval::parseSubjectSplit(subjectsText.value_or("all"));
    if (!split) return line.usageError(split.error().message);
    return realSets(*recordingsDir, *split, static_cast<std::size_t>(takes.value_or(1)), band,
                    json);
  }
  if (subjectsText || takes)
    return line.usageError("--subjects and --takes need --recordings with the real sets");
  auto groups = recordingsDir ? eval::gradeLabelledFolder(*recordingsDir, band)
                              : eval::gradeVirtualPeople(
                                    static_cast<std::size_t>(people.value_or(5)), band, only, json);
  if (!groups) {
    std::fprintf(stderr, "tandem eval grading: %s\n", groups.error().message.c_str());
    return groups.error().code == ErrorCode::BadInput ? kExitBadInput : kExitFailure;
  }
  printGroups(*groups, json);
  if (plotPath) {
    if (auto r = eval::plotCosts(*groups, *plotPath); !r) {
      std::fprintf(stderr, "tandem eval grading: %s\n", r.error().message.c_str());
      return kExitFailure;
    }
    if (!json) std::printf("plot: %s\n", plotPath->c_str());
  }
  const bool pass = std::ranges::all_of(*groups, [](const eval::GroupResult& g) {
    return g.product.separated && g.product.correctAllGood &&
           (g.movedLimbs.empty() || g.product.mistakesNamed);
  });
  return pass ? kExitOk : kExitFailure;
}

}  // namespace tandem::cli
