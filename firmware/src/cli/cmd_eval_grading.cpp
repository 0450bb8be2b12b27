// tandem eval grading [--json] [--plot FILE.png] [--recordings DIR [--subjects S]] [--people N]
// [--window W]
// Grading evaluation (SPEC §13 "Grading"; paper III-B), both methods on the same performances:
//  - default: virtual people (drivers/virtual, SDK-like skeletons of the front sensor) of several
//    statures, tempos and a few degrees of trunk lean, each exercise correct and with its
//    mistake, against a simulated expert (1.80 m);
//  - --recordings DIR with DIR/correct/* and DIR/incorrect/*: labelled recordings; the first
//    correct file (by name) is the expert;
//  - --recordings DIR holding ui-prmd/, irds/ or kimore/ (the shared data's layout,
//    eval/real_sets.hpp): the real sets' figures per exercise and pooled (eval/real_grading.hpp),
//    for the subjects --subjects keeps.
// Per exercise: session costs, AUC, the limb named worst, and SPEC §7.1's test (every mistaken
// performance costs more than every correct one; correct: every limb Z >= 0.6 at the end and for
// >= 95 % of graded frames live; mistaken: the worst limb one that the mistake moves, Z < 0.3).
// Exit code 0 when the product method passes every check, 1 when it does not.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/json.hpp"
#include "cli/number.hpp"
#include "cli/recording_input.hpp"
#include "demo/demo_run.hpp"
#include "eval/grading_eval.hpp"
#include "eval/grading_plot.hpp"
#include "eval/real_grading.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::cli {
namespace {

namespace fs = std::filesystem;
using namespace tandem::virt;
using eval::GroupResult;
using eval::MethodResult;

// Limbs by name groups (joints.hpp's limb indices).
std::vector<std::size_t> limbsNamed(std::initializer_list<std::string_view> names) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < kLimbCount; ++k) {
    for (std::string_view n : names) {
      if (limbName(k).find(n) != std::string_view::npos) out.push_back(k);
    }
  }
  return out;
}

// The limbs each mistake moves (motion.hpp describes the mistakes). A trunk that leans or rocks
// turns the arms with it in the body frame.
std::vector<std::size_t> movedBy(Exercise e) {
  switch (e) {
    case Exercise::BarCurl:        // the whole arm swings, the trunk rocks back
    case Exercise::VerticalPress:  // the back inclines
    case Exercise::BrushKnee:      // leans forward, the brushing hand stops at the belly
      return limbsNamed({"spine", "neck", "collarbone", "arm", "forearm", "hand"});
    case Exercise::Marching:     // stiff legs
    case Exercise::HorseStance:  // feet too close, knees out
      return limbsNamed({"thigh", "shin", "foot"});
    case Exercise::HorseMane:  // no waist turn, no bow stance, the arm too high: everything
      return limbsNamed({"spine", "neck", "collarbone", "arm", "forearm", "hand", "hip", "thigh",
                         "shin", "foot"});
  }
  return {};
}

// One virtual person: statures and leans spread over the range, tempo and the rest from the seed.
PersonVariation person(std::size_t k, std::size_t count) {
  PersonVariation v = PersonVariation::fromSeed(2 + k);
  const float t = count > 1 ? float(k) / float(count - 1) : 0.5f;
  v.shape.stature = 1.55f + 0.40f * t;
  // A few degrees of trunk lean, alternating forward and back, growing to 3 degrees.
  v.posture.lean += (k % 2 ? -3.0f : 3.0f) * (0.4f + 0.6f * t);
  return v;
}

// Two repetitions and the start delay, seen by the front sensor in skeleton-level mode
// (visibility rendered at 320x240: the SDK model needs only visibility). up: minus gravity in
// the sensor's frame (the accelerometer).
std::vector<Skeleton> perform(Exercise e, bool mistake, const PersonVariation& v,
                              std::uint64_t sensorSeed, Vec3& up) {
  ManualClock clock;
  auto perf = std::make_shared<Performance>(exerciseClip(e, mistake), v);
  VirtualRoom room(perf, clock);
  VirtualKinectOptions o;
  o.placement = *namedPlacement("front");
  o.seed = sensorSeed;
  o.intrinsics = demo::halfResolution(kinectV1Intrinsics());
  VirtualKinect k(room, o);
  up = -k.gravity().value_or(Vec3(0, -1, 0)).normalized();
  // Until the person has performed both repetitions (performance time, after their own time
  // warp), as the kiosk's session lasts the routine and a grace period: a recording cut at a
  // wall-clock length would stop some people before the last step, and the cost closed at the
  // expert's end charges that to them.
  const double clipEnd = 2.0 * exerciseClip(e, mistake).cycleSeconds();
  std::uint64_t frames = 0;
  while (frames < 30 * 120 && v.warp(double(frames) / 30.0 - v.startDelay) < clipEnd) ++frames;
  ++frames;  // the frame at the end itself
  std::vector<Skeleton> out;
  out.reserve(frames);
  for (std::uint64_t f = 0; f < frames; ++f) {
    k.renderFrame(f);
    out.push_back(k.sdkSkeleton());
  }
  return out;
}

Result<GroupResult> runGroup(std::string name, const std::vector<Skeleton>& expert,
                             std::optional<Vec3> expertUp,
                             const std::vector<std::pair<std::string, bool>>& labels,
                             const std::vector<std::vector<Skeleton>>& perfs,
                             const std::vector<std::optional<Vec3>>& ups,
                             std::vector<std::size_t> moved, std::size_t window) {
  GroupResult g;
  g.name = std::move(name);
  g.movedLimbs = std::move(moved);
  for (GradingMethod m : {GradingMethod::Paper, GradingMethod::Product}) {
    MethodResult all;
    // Per performance (each may have its own up).
    std::vector<std::vector<Skeleton>> one(1);
    std::vector<std::pair<std::string, bool>> oneLabel(1);
    std::vector<float> correct, mistaken;
    all.correctAllGood = all.mistakesNamed = true;
    for (std::size_t k = 0; k < perfs.size(); ++k) {
      GradingOptions o;
      o.window = window;
      o.method = m;
      o.nu = m == GradingMethod::Paper ? paperSensitivity() : defaultSensitivity();
      if (m == GradingMethod::Product) {
        o.expertUp = expertUp;
        o.userUp = ups[k];
      }
      one[0] = perfs[k];
      oneLabel[0] = labels[k];
      auto r = eval::evaluate(expert, oneLabel, one, g.movedLimbs, o);
      if (!r) return std::unexpected(r.error());
      all.performances.push_back(r->performances[0]);
      all.correctAllGood = all.correctAllGood && r->correctAllGood;
      all.mistakesNamed = all.mistakesNamed && r->mistakesNamed;
      (labels[k].second ? mistaken : correct).push_back(r->performances[0].cost);
    }
    all.auc = eval::areaUnderCurve(correct, mistaken);
    all.separated = !correct.empty() && !mistaken.empty() &&
                    *std::ranges::min_element(mistaken) > *std::ranges::max_element(correct);
    (m == GradingMethod::Paper ? g.paper : g.product) = std::move(all);
  }
  return g;
}

std::string limbStr(std::size_t limb) {
  return std::string(limbName(limb));
}

void printText(const std::vector<GroupResult>& groups) {
  for (const GroupResult& g : groups) {
    std::printf("\n== %s ==\n", g.name.c_str());
    for (const auto* m : {&g.paper, &g.product}) {
      const bool product = m == &g.product;
      std::printf("  %s method: AUC %.3f, %s; correct all limbs >= %.1f: %s; mistakes named: %s\n",
                  product ? "product" : "paper  ", double(m->auc),
                  m->separated ? "every mistake costs more" : "NOT separated",
                  double(eval::kGoodLimb), m->correctAllGood ? "yes" : "NO",
                  m->mistakesNamed ? "yes" : "NO");
      for (const eval::Performance& p : m->performances) {
        std::printf("    %-9s %-44s cost %8.4f  worst %-16s Z %.2f  live>=%.1f %5.1f%% (%s)\n",
                    p.mistaken ? "mistaken" : "correct", p.who.c_str(), double(p.cost),
                    limbStr(p.worstLimb).c_str(), double(p.finalScores[p.worstLimb]),
                    double(eval::kGoodLimb), 100.0 * double(p.liveGoodShare),
                    limbStr(p.liveWorstLimb).c_str());
      }
    }
  }
  std::printf("\n%-16s %9s %9s   %s\n", "", "AUC paper", "product", "product checks");
  for (const GroupResult& g : groups) {
    std::printf("%-16s %9.3f %9.3f   separated %s, correct good %s, mistakes named %s\n",
                g.name.c_str(), double(g.paper.auc), double(g.product.auc),
                g.product.separated ? "yes" : "NO", g.product.correctAllGood ? "yes" : "NO",
                g.product.mistakesNamed ? "yes" : "NO");
  }
}

void printJson(const std::vector<GroupResult>& groups) {
  JsonWriter j;
  j.beginObject().key("groups").beginArray();
  for (const GroupResult& g : groups) {
    j.beginObject().key("name").value(g.name).key("moved_limbs").beginArray();
    for (std::size_t l : g.movedLimbs) j.value(limbName(l));
    j.endArray();
    for (const auto* m : {&g.paper, &g.product}) {
      j.key(m == &g.paper ? "paper" : "product").beginObject();
      j.key("auc").value(double(m->auc)).key("separated").value(m->separated ? "yes" : "no");
      j.key("correct_all_good").value(m->correctAllGood ? "yes" : "no");
      j.key("mistakes_named").value(m->mistakesNamed ? "yes" : "no");
      j.key("performances").beginArray();
      for (const eval::Performance& p : m->performances) {
        j.beginObject().key("who").value(p.who).key("mistaken").value(p.mistaken ? 1 : 0);
        j.key("cost").value(double(p.cost)).key("worst_limb").value(limbName(p.worstLimb));
        j.key("worst_score").value(double(p.finalScores[p.worstLimb]));
        j.key("live_good_share").value(double(p.liveGoodShare));
        j.key("limbs").beginObject();
        for (std::size_t k = 0; k < kLimbCount; ++k)
          j.key(limbName(k)).value(double(p.finalScores[k]));
        j.endObject().endObject();
      }
      j.endArray().endObject();
    }
    j.endObject();
  }
  j.endArray().endObject();
  std::printf("%s\n", j.str().c_str());
}

Result<std::vector<GroupResult>> virtualPeople(std::size_t people, std::size_t window,
                                               std::optional<Exercise> only, bool quiet) {
  std::vector<GroupResult> groups;
  PersonVariation expertPerson = PersonVariation::fromSeed(1);
  expertPerson.shape.stature = 1.80f;
  for (Exercise e : kExercises) {
    if (only && *only != e) continue;
    if (!quiet)
      std::fprintf(stderr, "%.*s ...\n", int(exerciseName(e).size()), exerciseName(e).data());
    Vec3 expertUp;
    const auto expert = perform(e, false, expertPerson, 1, expertUp);
    std::vector<std::pair<std::string, bool>> labels;
    std::vector<std::vector<Skeleton>> perfs;
    std::vector<std::optional<Vec3>> ups;
    for (std::size_t k = 0; k < people; ++k) {
      const PersonVariation v = person(k, people);
      char who[96];
      std::snprintf(who, sizeof who, "person %zu (%.2f m, tempo %.2f, lean %+.1f)", k + 2,
                    double(v.shape.stature), double(v.tempo), double(v.posture.lean));
      for (bool mistake : {false, true}) {
        Vec3 up;
        perfs.push_back(perform(e, mistake, v, (k + 2) * 7 + (mistake ? 1 : 0), up));
        ups.emplace_back(up);
        labels.emplace_back(who, mistake);
      }
    }
    auto g = runGroup(std::string(exerciseName(e)), expert, expertUp, labels, perfs, ups,
                      movedBy(e), window);
    if (!g) return std::unexpected(g.error());
    groups.push_back(std::move(*g));
  }
  return groups;
}

Result<std::vector<GroupResult>> recordings(const fs::path& dir, std::size_t window) {
  std::vector<std::pair<fs::path, bool>> files;
  for (auto [sub, mistaken] : {std::pair{"correct", false}, std::pair{"incorrect", true}}) {
    std::error_code ec;
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(dir / sub, ec)) {
      if (e.is_regular_file() || e.is_symlink()) found.push_back(e.path());
    }
    if (ec) return fail(ErrorCode::BadInput, (dir / sub).string() + ": " + ec.message());
    std::ranges::sort(found);
    for (auto& f : found) files.emplace_back(f, mistaken);
  }
  const auto expertIt = std::ranges::find_if(files, [](const auto& f) { return !f.second; });
  if (expertIt == files.end())
    return fail(ErrorCode::BadInput, dir.string() + "/correct has no recording");
  auto expert = loadRecording(expertIt->first.string(), std::nullopt);
  if (!expert) return std::unexpected(expert.error());
  std::vector<std::pair<std::string, bool>> labels;
  std::vector<std::vector<Skeleton>> perfs;
  std::vector<std::optional<Vec3>> ups;
  for (const auto& [path, mistaken] : files) {
    if (path == expertIt->first) continue;
    auto r = loadRecording(path.string(), std::nullopt);
    if (!r) return std::unexpected(r.error());
    labels.emplace_back(path.filename().string(), mistaken);
    perfs.push_back(std::move(*r));
    ups.emplace_back(std::nullopt);
  }
  auto g = runGroup(dir.filename().string(), *expert, std::nullopt, labels, perfs, ups, {}, window);
  if (!g) return std::unexpected(g.error());
  return std::vector<GroupResult>{std::move(*g)};
}


bool isLabelledFolder(const fs::path& dir) {
  return fs::is_directory(dir / "correct") && fs::is_directory(dir / "incorrect");
}

void printRealText(const std::vector<eval::ExerciseFigures>& figures,
                   const std::vector<eval::GradedGroup>& graded, const eval::SubjectSplit& split) {
  std::printf("subjects: %s\n", split.describe().c_str());
  for (const eval::GradedGroup& g : graded) {
    if (g.group->set == eval::RealSet::Kimore) continue;
    std::printf("  %-8.*s %-10s %-4s AUC paper %.3f product %.3f\n",
                int(eval::realSetName(g.group->set).size()), eval::realSetName(g.group->set).data(),
                g.group->exercise.c_str(), g.group->expert.subject.c_str(),
                double(eval::groupAuc(g, GradingMethod::Paper)),
                double(eval::groupAuc(g, GradingMethod::Product)));
  }
  std::printf("\n%-8s %-10s | %-28s | %-28s\n", "set", "exercise", "paper", "product");
  for (const eval::ExerciseFigures& f : figures) {
    const auto set = eval::realSetName(f.set);
    if (f.set == eval::RealSet::Kimore) {
      std::printf("%-8.*s %-10s | -rho TS %5.2f PO %5.2f CF %5.2f | -rho TS %5.2f PO %5.2f CF %5.2f"
                  "  (%zu takes)\n",
                  int(set.size()), set.data(), f.exercise.c_str(), double(f.paperScored.rhoTotal),
                  double(f.paperScored.rhoPosture), double(f.paperScored.rhoGoal),
                  double(f.productScored.rhoTotal), double(f.productScored.rhoPosture),
                  double(f.productScored.rhoGoal), f.productScored.takes);
    } else {
      auto cell = [](const eval::LabelledFigures& l) {
        char b[64];
        std::snprintf(b, sizeof b, "AUC %.3f, %2zu/%-2zu more, %2zu sep", double(l.meanAuc),
                      l.ordered, l.groups, l.separated);
        return std::string(b);
      };
      std::printf("%-8.*s %-10s | %-28s | %-28s\n", int(set.size()), set.data(),
                  f.exercise.c_str(), cell(f.paperLabelled).c_str(),
                  cell(f.productLabelled).c_str());
    }
  }
}

void printRealJson(const std::vector<eval::ExerciseFigures>& figures,
                   const std::vector<eval::GradedGroup>& graded, const eval::SubjectSplit& split) {
  JsonWriter j;
  j.beginObject().key("subjects").value(split.describe()).key("exercises").beginArray();
  for (const eval::ExerciseFigures& f : figures) {
    j.beginObject().key("set").value(eval::realSetName(f.set)).key("exercise").value(f.exercise);
    for (int m = 0; m < 2; ++m) {
      j.key(m ? "product" : "paper").beginObject();
      if (f.set == eval::RealSet::Kimore) {
        const eval::ScoredFigures& s = m ? f.productScored : f.paperScored;
        j.key("takes").value(s.takes).key("rho_ts").value(double(s.rhoTotal));
        j.key("rho_po").value(double(s.rhoPosture)).key("rho_cf").value(double(s.rhoGoal));
      } else {
        const eval::LabelledFigures& l = m ? f.productLabelled : f.paperLabelled;
        j.key("groups").value(l.groups).key("mistaken_cost_more").value(l.ordered);
        j.key("separated").value(l.separated).key("mean_auc").value(double(l.meanAuc));
      }
      j.endObject();
    }
    j.endObject();
  }
  j.endArray().key("groups").beginArray();
  for (const eval::GradedGroup& g : graded) {
    j.beginObject().key("set").value(eval::realSetName(g.group->set));
    j.key("exercise").value(g.group->exercise).key("expert").value(g.group->expert.path.string());
    j.key("expert_takes").value(1 + g.group->moreExpertTakes.size());
    j.key("takes").beginArray();
    for (const eval::GradedTake& t : g.takes) {
      j.beginObject().key("file").value(t.take->path.filename().string());
      j.key("subject").value(t.take->subject);
      if (g.group->set == eval::RealSet::Kimore) {
        j.key("ts").value(double(t.take->scores.total));
      } else {
        j.key("mistaken").value(t.take->mistaken ? 1 : 0);
      }
      j.key("paper").value(double(t.paperCost)).key("product").value(double(t.productCost));
      j.key("product_joints").beginObject();
      for (std::size_t i = 1; i < kJointCount; ++i)
        j.key(jointName(i)).value(double(t.productJoints[i]));
      j.endObject().endObject();
    }
    j.endArray().endObject();
  }
  j.endArray().endObject();
  std::printf("%s\n", j.str().c_str());
}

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
  const auto figures = eval::realFigures(*graded);
  if (json) {
    printRealJson(figures, *graded, split);
  } else {
    printRealText(figures, *graded, split);
  }
  return kExitOk;
}

}  // namespace

int runEvalGrading(std::span<const std::string_view> argv) {
  CommandLine line("eval grading",
                   "Session costs, AUC and worst limbs of virtual (or labelled real) people.");
  std::optional<std::string> plotPath, recordingsDir, peopleText, windowText, exerciseText,
      subjectsText, takesText;
  bool json = false;
  line.flag("json", json, "print JSON")
      .value("plot", "FILE.png", plotPath, "plot the session costs")
      .value("recordings", "DIR", recordingsDir,
             "real recordings instead of virtual people: DIR/correct/* and DIR/incorrect/* (the "
             "first correct file the expert), or a folder holding ui-prmd/, irds/ or kimore/")
      .value("subjects", "all|odd|even|LIST", subjectsText,
             "with ui-prmd/, irds/, kimore/: grade only every other subject of each set (odd: "
             "the 1st, 3rd, ...), or those named (e.g. s01,s03; default all)")
      .value("takes", "K", takesText,
             "with ui-prmd/, irds/, kimore/: the routine holds the first K correct repetitions "
             "(KIMORE: the first K experts' recordings), each take graded against the nearest "
             "(1-5, default 1)")
      .value("people", "N", peopleText, "virtual people per exercise, 2-12 (default 5)")
      .value("window", "W", windowText, "the DTW band in expert frames (default 0: full width)")
      .value("exercise", "NAME", exerciseText, "only this exercise")
      .notes("Exit 0 when the product grading passes every check, 1 when not, 2 on bad input.");
  if (auto exit = line.parse(argv)) return *exit;
  auto whole = [&](const std::optional<std::string>& v, std::string_view key, double fallback,
                   double lo, double hi) -> Result<double> {
    if (!v) return fallback;
    auto n = parseNumber(*v, "--" + std::string(key));
    if (!n) return n;
    if (*n < lo || *n > hi || std::floor(*n) != *n) {
      return fail(ErrorCode::InvalidArgument,
                  "--" + std::string(key) + " must be a whole number in " +
                      std::to_string(int(lo)) + ".." + std::to_string(int(hi)));
    }
    return n;
  };
  auto people = whole(peopleText, "people", 5, 2, 12);
  auto window = whole(windowText, "window", 0, 0, 100000);
  if (!people || !window) {
    return line.usageError((!people ? people : window).error().message);
  }
  std::optional<Exercise> only;
  if (auto& e = exerciseText) {
    only = exerciseByName(*e);
    if (!only) {
      return line.usageError("unknown exercise '" + *e + "'");
    }
  }
  if (recordingsDir && !isLabelledFolder(*recordingsDir) && fs::is_directory(*recordingsDir)) {
    auto split = eval::parseSubjectSplit(subjectsText.value_or("all"));
    if (!split) return line.usageError(split.error().message);
    auto takes = whole(takesText, "takes", 1, 1, 5);
    if (!takes) return line.usageError(takes.error().message);
    return realSets(*recordingsDir, *split, std::size_t(*takes), std::size_t(*window), json);
  }
  if (subjectsText || takesText)
    return line.usageError("--subjects and --takes need --recordings with the real sets");
  auto groups = recordingsDir
                    ? recordings(*recordingsDir, std::size_t(*window))
                    : virtualPeople(std::size_t(*people), std::size_t(*window), only, json);
  if (!groups) {
    std::fprintf(stderr, "tandem eval grading: %s\n", groups.error().message.c_str());
    return groups.error().code == ErrorCode::BadInput ? kExitBadInput : kExitFailure;
  }
  if (json) {
    printJson(*groups);
  } else {
    printText(*groups);
  }
  if (plotPath) {
    if (auto r = eval::plotCosts(*groups, *plotPath); !r) {
      std::fprintf(stderr, "tandem eval grading: %s\n", r.error().message.c_str());
      return kExitFailure;
    }
    if (!json) std::printf("plot: %s\n", plotPath->c_str());
  }
  const bool pass = std::ranges::all_of(*groups, [](const GroupResult& g) {
    return g.product.separated && g.product.correctAllGood &&
           (g.movedLimbs.empty() || g.product.mistakesNamed);
  });
  return pass ? kExitOk : kExitFailure;
}

}  // namespace tandem::cli
