#include "eval/real_sets.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>
#include <ranges>

#include "io/text_file.hpp"

namespace tandem::eval {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() || e.is_symlink()) out.push_back(e.path());
  }
  std::ranges::sort(out);
  return out;
}

std::vector<fs::path> foldersIn(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory()) out.push_back(e.path());
  }
  std::ranges::sort(out);
  return out;
}

// Each subject's place among those of its set, from 1, by subject number.
void numberSubjects(std::vector<RealTake*> takes) {
  std::map<std::pair<std::string, int>, std::size_t> ordinal;  // (clinical group, number)
  auto key = [](const std::string& subject) {
    const std::size_t digits = subject.find_first_of("0123456789");
    int n = 0;
    if (digits != std::string::npos)
      std::from_chars(subject.data() + digits, subject.data() + subject.size(), n);
    return std::pair{subject.substr(0, digits == std::string::npos ? subject.size() : digits), n};
  };
  for (const RealTake* t : takes) ordinal[key(t->subject)] = 0;
  std::map<std::string, std::size_t> count;
  for (auto& [k, v] : ordinal) v = ++count[k.first];
  for (RealTake* t : takes) t->ordinal = ordinal[key(t->subject)];
}

// ui-prmd/mXX/{correct,incorrect}/mXX_sYY_eZZ.txt
// The first `count` correct takes of g.takes become the expert's (the first in g.expert).
bool takeExperts(RealGroup& g, std::size_t count) {
  std::vector<RealTake> rest;
  std::vector<RealTake> experts;
  for (RealTake& t : g.takes) {
    (!t.mistaken && experts.size() < count ? experts : rest).push_back(std::move(t));
  }
  g.takes = std::move(rest);
  if (experts.size() < count || g.takes.empty()) return false;
  g.expert = experts.front();
  g.moreExpertTakes.assign(experts.begin() + 1, experts.end());
  return true;
}

void uiPrmd(const fs::path& root, std::vector<RealGroup>& out, std::size_t expertTakes) {
  for (const fs::path& movement : foldersIn(root)) {
    std::map<std::string, RealGroup> bySubject;
    for (auto [sub, mistaken] : {std::pair{"correct", false}, std::pair{"incorrect", true}}) {
      for (const fs::path& f : filesIn(movement / sub)) {
        const std::string name = f.filename().string();
        const std::size_t s = name.find("_s");
        if (s == std::string::npos || name.size() < s + 4) continue;
        RealTake t;
        t.path = f;
        t.subject = name.substr(s + 1, 3);
        t.mistaken = mistaken;
        RealGroup& g = bySubject[t.subject];
        g.set = RealSet::UiPrmd;
        g.exercise = movement.filename().string();
        g.takes.push_back(t);
      }
    }
    for (auto& [subject, g] : bySubject) {
      std::ranges::stable_sort(g.takes, {}, &RealTake::mistaken);  // correct ones first, by name
      if (takeExperts(g, expertTakes)) out.push_back(std::move(g));
    }
  }
}

// irds/Subject_Date_Gesture_Rep_Label_Position.txt
void irds(const fs::path& root, std::vector<RealGroup>& out, std::size_t expertTakes) {
  struct Rep {
    std::string name;
    RealTake take;
  };
  std::map<std::pair<int, int>, std::vector<Rep>> byGesture;  // (subject, gesture)
  for (const fs::path& f : filesIn(root)) {
    int subject, date, gesture, rep, label;
    if (std::sscanf(f.filename().c_str(), "%d_%d_%d_%d_%d", &subject, &date, &gesture, &rep,
                    &label) != 5 ||
        (label != 1 && label != 2)) {
      continue;
    }
    RealTake t;
    t.path = f;
    t.subject = std::to_string(subject);
    t.mistaken = label == 2;
    byGesture[{subject, gesture}].push_back({f.filename().string(), std::move(t)});
  }
  for (auto& [key, reps] : byGesture) {
    std::ranges::sort(reps, {}, &Rep::name);
    const bool both = std::ranges::any_of(reps, [](const Rep& r) { return r.take.mistaken; });
    if (!both) continue;
    RealGroup g;
    g.set = RealSet::Irds;
    g.exercise = "gesture " + std::to_string(key.second);
    for (const Rep& r : reps) g.takes.push_back(r.take);
    if (takeExperts(g, expertTakes)) out.push_back(std::move(g));
  }
}

// kimore/scores.tsv: file, group, subject, exercise, TS, PO, CF (a header line first).
Result<void> kimore(const fs::path& root, std::vector<RealGroup>& out, std::size_t expertTakes) {
  const fs::path table = root / "scores.tsv";
  auto text = io::readTextFile(table.string());
  if (!text) return std::unexpected(text.error());
  std::map<std::string, RealGroup> byExercise;
  std::size_t lineNo = 0;
  for (auto lineRange : std::views::split(*text, '\n')) {
    ++lineNo;
    std::string line(lineRange.begin(), lineRange.end());
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineNo == 1 || line.empty()) continue;
    std::vector<std::string> cells;
    for (auto c : std::views::split(line, '\t')) cells.emplace_back(c.begin(), c.end());
    RealTake t;
    if (cells.size() != 7 || std::sscanf(cells[4].c_str(), "%f", &t.scores.total) != 1 ||
        std::sscanf(cells[5].c_str(), "%f", &t.scores.posture) != 1 ||
        std::sscanf(cells[6].c_str(), "%f", &t.scores.goal) != 1) {
      return fail(ErrorCode::BadInput, table.string() + ": line " + std::to_string(lineNo) +
                                           ": expected file, group, subject, exercise, TS, PO, CF");
    }
    t.path = root / cells[0];
    t.subject = cells[2];
    const std::string exercise = fs::path(cells[0]).parent_path().string();
    if (!fs::exists(t.path)) continue;
    RealGroup& g = byExercise[exercise];
    g.set = RealSet::Kimore;
    g.exercise = exercise;
    g.takes.push_back(std::move(t));
  }
  for (auto& [name, g] : byExercise) {
    std::vector<RealTake*> all;
    for (RealTake& t : g.takes) all.push_back(&t);
    numberSubjects(all);
    // The routine: the recordings of the first experts (group "E", by ID).
    std::vector<RealTake> experts, rest;
    for (RealTake& t : g.takes) {
      const bool expert = t.subject.starts_with("E_") && t.ordinal <= expertTakes;
      (expert ? experts : rest).push_back(std::move(t));
    }
    std::ranges::sort(experts, {}, &RealTake::ordinal);
    if (experts.size() < expertTakes || rest.empty()) continue;
    g.takes = std::move(rest);
    g.expert = experts.front();
    g.moreExpertTakes.assign(experts.begin() + 1, experts.end());
    out.push_back(std::move(g));
  }
  return {};
}

}  // namespace

std::string_view realSetName(RealSet s) noexcept {
  switch (s) {
    case RealSet::UiPrmd:
      return "ui-prmd";
    case RealSet::Irds:
      return "irds";
    case RealSet::Kimore:
      return "kimore";
  }
  return "";
}

Result<std::vector<RealGroup>> findRealSets(const fs::path& dir, std::size_t expertTakes) {
  std::vector<RealGroup> out;
  auto here = [&](std::string_view name) {
    return dir.filename() == name ? dir : dir / name;
  };
  // A labelled set's groups, its subjects numbered over all of its takes.
  auto labelledSet = [&](std::string_view name, auto read) {
    if (!fs::is_directory(here(name))) return;
    const std::size_t first = out.size();
    read(here(name), out, expertTakes);
    std::vector<RealTake*> all;
    for (std::size_t k = first; k < out.size(); ++k) {
      all.push_back(&out[k].expert);
      for (RealTake& t : out[k].moreExpertTakes) all.push_back(&t);
      for (RealTake& t : out[k].takes) all.push_back(&t);
    }
    numberSubjects(all);
  };
  labelledSet("ui-prmd", uiPrmd);
  labelledSet("irds", irds);
  if (fs::is_directory(here("kimore"))) {
    if (auto r = kimore(here("kimore"), out, expertTakes); !r) return std::unexpected(r.error());
  }
  if (out.empty()) {
    return fail(ErrorCode::NotFound,
                dir.string() + ": no ui-prmd/, irds/ or kimore/ recordings found there");
  }
  return out;
}

bool SubjectSplit::keeps(const RealTake& t) const noexcept {
  switch (kind) {
    case Kind::All:
      return true;
    case Kind::Odd:
      return t.ordinal % 2 == 1;
    case Kind::Even:
      return t.ordinal % 2 == 0;
    case Kind::Named:
      return std::ranges::find(names, t.subject) != names.end();
  }
  return false;
}

std::string SubjectSplit::describe() const {
  switch (kind) {
    case Kind::All:
      return "all";
    case Kind::Odd:
      return "odd";
    case Kind::Even:
      return "even";
    case Kind::Named: {
      std::string s;
      for (const std::string& n : names) s += (s.empty() ? "" : ",") + n;
      return s;
    }
  }
  return "";
}

Result<SubjectSplit> parseSubjectSplit(std::string_view text) {
  SubjectSplit s;
  if (text == "all") return s;
  if (text == "odd" || text == "even") {
    s.kind = text == "odd" ? SubjectSplit::Kind::Odd : SubjectSplit::Kind::Even;
    return s;
  }
  s.kind = SubjectSplit::Kind::Named;
  for (auto part : std::views::split(text, ',')) {
    std::string name(part.begin(), part.end());
    if (name.empty()) {
      return fail(ErrorCode::InvalidArgument,
                  "--subjects: expected all, odd, even or a list of names like s01,s03");
    }
    s.names.push_back(std::move(name));
  }
  if (s.names.empty()) {
    return fail(ErrorCode::InvalidArgument,
                "--subjects: expected all, odd, even or a list of names like s01,s03");
  }
  return s;
}

}  // namespace tandem::eval
