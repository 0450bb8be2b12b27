#pragma once
// The repetition evaluation (SPEC §13 "repetitions on real repetitions played in a row"):
//  - virtual people (drivers/virtual) doing whole performances of each exercise, correct and with
//    its mistake, counted against a virtual expert's recording and checked against the truth
//    (repetition_truth.hpp): the count exactly, and each worked angle's range per repetition;
//    what is counted is what the box counts, the voted skeleton of the front and left45 sensors,
//    from their SDK-like skeletons or (depth) from their depth images through the tracker;
//  - real recordings of one repetition per file (UI-PRMD's layout, mXX/{correct,incorrect}/
//    mXX_sYY_eZZ.txt): k files of one person and movement played one after another are k
//    repetitions, counted against one repetition of another person.

#include <string>
#include <string_view>
#include <vector>

#include "core/repetitions.hpp"

namespace tandem::eval {

struct VirtualRepCheck {
  std::string who;
  bool mistaken = false;
  std::size_t truth = 0, counted = 0;
  std::size_t expertCount = 0;  // what the expert's excursions alone counted (repetitions.hpp)
  std::size_t ranged = 0;       // the counted repetitions that have a range
  MotionAngles worstError{};  // per angle, the largest |measured - true| range over repetitions
  MotionAngles meanError{};   // per angle, the mean of measured - true range over repetitions
};

struct VirtualRepGroup {
  std::string exercise;
  std::size_t expertRepetitions = 0, phases = 0;
  std::array<bool, kMotionAngleCount> worked{};
  MotionAngles target{};
  std::vector<VirtualRepCheck> checks;
  std::size_t uncalibrated = 0;  // performances whose calibration was refused (true placement used)
};

// people: virtual people per exercise, each correct and mistaken; only: that exercise alone
// (its name, as `tandem simulate --list` gives it; empty: all of them). keepDir (not empty):
// each performance's voted skeletons are kept there, and read from there by a later run with the
// same people and source (from depth, the tracker's output is nearly all of the time); a
// change to the virtual scene, the tracker or the voting needs an empty folder.
Result<std::vector<VirtualRepGroup>> evaluateVirtualRepetitions(std::size_t people,
                                                                bool depth = false,
                                                                std::string_view only = {},
                                                                const std::string& keepDir = {});

struct SequenceCount {
  std::string movement;
  int subject = 0;
  bool correct = true;
  std::size_t truth = 0, counted = 0;
  std::size_t liveAtEnd = 0;  // the live count as the last file ended
  int firstTake = 1;          // the sequence's first file (e01 or e05)
  std::size_t expertCount = 0, halves = 0;  // the expert's count alone, its half repetitions
  OwnRepeats own;                            // the person's own motion (own_repetitions.hpp)
};

// dir: the folder of mXX/{correct,incorrect}; k = 1..maxRepetitions files per sequence.
Result<std::vector<SequenceCount>> evaluateRepeatedRecordings(const std::string& dir,
                                                              std::size_t maxRepetitions = 6);

}  // namespace tandem::eval
