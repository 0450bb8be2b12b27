// tandem eval reps [--json] [--people N] [--exercise NAME] [--depth] [--keep DIR]
//                  [--recordings DIR]
// The repetition evaluation (SPEC §13; eval/reps_eval.hpp):
//  - default: virtual people, each exercise correct and with its mistake, whole performances of
//    two to four repetitions against a virtual expert's two: the count against the truth, and the
//    largest error of each worked angle's range per repetition, on the voted skeleton of the
//    front and left45 sensors (their SDK-like skeletons; --depth: their depth images through the
//    tracker); --keep DIR: the voted skeletons kept in DIR and read back by the next run, so
//    that a change to the counting or the ranges is measured from depth in seconds;
//  - --recordings DIR: one-repetition files (UI-PRMD's layout) played k = 1..6 in a row, each
//    sequence counted against one repetition of another person; the share counted right, on the
//    subjects the constants were chosen on (1, 2) and on the others.
// Exit 0 when every check passes (virtual: every count exact, every worked range within 5
// degrees, 8 from depth; recordings: >= 95 % counted right on the subjects left out), 1 when not.

#include <cstdio>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/reps_report.hpp"

namespace tandem::cli {

int runEvalReps(std::span<const std::string_view> argv) {
  CommandLine line("eval reps", "Repetitions and range of motion against the truth.");
  std::optional<std::string> recordingsDir, exercise, keepDir;
  std::optional<long long> people;
  bool json = false, depth = false, wrong = false;
  line.flag("json", json, "print JSON")
      .flag("wrong", wrong, "with --recordings: list each sequence counted wrong")
      .flag("depth", depth, "the sensors' depth images through the tracker, not their skeletons")
      .value("exercise", "NAME", exercise, "that virtual exercise alone (default: all of them)")
      .value("keep", "DIR", keepDir,
             "keep each virtual performance's voted skeletons in DIR, and read them from there "
             "when kept (empty it after a change to the scene, the tracker or the voting)")
      .whole("people", "N", people, "virtual people per exercise, 2-12 (default 5)", 2, 12)
      .value("recordings", "DIR", recordingsDir,
             "one-repetition files (mXX/{correct,incorrect}/mXX_sYY_eZZ.txt) played "
             "1-6 in a row instead of virtual people")
      .notes("Exit 0 when every check passes, 1 when not, 2 on bad input.");
  if (auto exit = line.parse(argv)) return *exit;
  if (recordingsDir) {
    auto seqs = eval::evaluateRepeatedRecordings(*recordingsDir);
    if (!seqs) {
      std::fprintf(stderr, "tandem eval reps: %s\n", seqs.error().message.c_str());
      return kExitBadInput;
    }
    return printRepeatedRecordings(*seqs, json, wrong) ? kExitOk : kExitFailure;
  }
  auto groups =
      eval::evaluateVirtualRepetitions(static_cast<std::size_t>(people.value_or(5)), depth,
                                       exercise.value_or(""), keepDir.value_or(""));
  if (!groups) {
    std::fprintf(stderr, "tandem eval reps: %s\n", groups.error().message.c_str());
    return kExitFailure;
  }
  return printVirtualReps(*groups, depth ? kDepthRangeToleranceDeg : kSkeletonRangeToleranceDeg,
                          json)
             ? kExitOk
             : kExitFailure;
}

}  // namespace tandem::cli
