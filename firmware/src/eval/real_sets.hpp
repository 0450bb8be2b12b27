#pragma once
// The real recordings that grading is developed and reported on (SPEC §13; ../shared/data
// README), found as their publishers lay them out:
//  - ui-prmd/mXX/{correct,incorrect}/mXX_sYY_eZZ.txt: per movement and subject one group, graded
//    against that subject's first correct repetition (the others and the incorrect ones);
//  - irds/Subject_Date_Gesture_Rep_Label_Position.txt (label 1 correct, 2 incorrect): per subject
//    and gesture with both labels one group, against its first correct repetition by file name
//    (as the folders of correct/ and incorrect/ recordings sort them: repetition 10 before 5);
//  - kimore/EsK/<ID>.csv with kimore/scores.tsv (clinicians' TS, PO, CF): per exercise one group,
//    everyone else against the recording of the first expert by ID.
// Subjects are numbered within their set (KIMORE: within its clinical group, by ID), so that
// every other one can be left out (SubjectSplit).

#include <filesystem>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace tandem::eval {

enum class RealSet { UiPrmd, Irds, Kimore };
std::string_view realSetName(RealSet s) noexcept;

struct ClinicalScores {
  float total = 0, posture = 0, goal = 0;  // KIMORE's TS (0-50), PO (0-15), CF (0-35)
};

struct RealTake {
  std::filesystem::path path;
  std::string subject;      // "s01", "215", "E_ID3"
  std::size_t ordinal = 0;  // the subject's place in its set (or clinical group), from 1
  bool mistaken = false;    // labelled sets
  ClinicalScores scores;    // KIMORE
};

// Takes graded against the expert's recordings (the routine's takes).
struct RealGroup {
  RealSet set = RealSet::UiPrmd;
  std::string exercise;  // "m01", "gesture 2", "Es1"
  RealTake expert;       // the first of the routine's takes
  std::vector<RealTake> moreExpertTakes;
  std::vector<RealTake> takes;
};

// The groups of every set found in dir (dir holding ui-prmd/, irds/, kimore/, or being one of
// them), each routine of expertTakes recordings: the first expertTakes correct repetitions
// (UI-PRMD, IntelliRehabDS; a group with fewer, or with nothing left to grade, is left out),
// the first expertTakes experts' recordings (KIMORE). NotFound when none is there; BadInput for
// a malformed scores.tsv.
Result<std::vector<RealGroup>> findRealSets(const std::filesystem::path& dir,
                                            std::size_t expertTakes = 1);

// Which subjects are graded: all, every other one (odd: the 1st, 3rd, ...; even: the 2nd, ...)
// or those named ("s01,s03", "E_ID1").
struct SubjectSplit {
  enum class Kind { All, Odd, Even, Named } kind = Kind::All;
  std::vector<std::string> names;
  bool keeps(const RealTake& t) const noexcept;
  std::string describe() const;
};
Result<SubjectSplit> parseSubjectSplit(std::string_view text);

}  // namespace tandem::eval
