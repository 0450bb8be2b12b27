// tandem score --expert FILE [--take FILE]... --user FILE [--window W] [--format F]
// [--method paper|product] [--json] Grades one skeleton recording against another through the
// live system's body frame and grading path (SPEC §7); with more takes of the expert, against
// the nearest (gradeAgainstTakes). --method product (the default) is the product's grading (SPEC §7.1:
// the session cost closed at the expert's end); --method paper is SPEC §7's literal formulas.

#include <algorithm>
#include <array>
#include <cstdio>
#include <numeric>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/json.hpp"
#include "cli/number.hpp"
#include "cli/recording_input.hpp"
#include "core/grading.hpp"
#include "core/repetitions.hpp"

namespace tandem::cli {
namespace {

constexpr std::string_view kNotes =
    "--method product (the default) closes the session cost at the expert's end (SPEC 7.1);\n"
    "--method paper is SPEC 7's literal formulas.";

void printText(const GradeResult& r, std::size_t expertFrames, std::size_t window,
               GradingMethod method) {
  std::printf("session cost %.4f over %zu user frames against %zu expert frames (%s, %s method)\n",
              static_cast<double>(r.sessionCost), r.frames, expertFrames,
              window ? ("window " + std::to_string(window)).c_str() : "full width",
              method == GradingMethod::Paper ? "paper" : "product");
  std::array<std::size_t, kLimbCount> order{};
  std::iota(order.begin(), order.end(), 0);
  std::ranges::sort(order, [&](auto a, auto b) { return r.limbScores[a] < r.limbScores[b]; });
  std::printf("\n%-18s %7s %9s\n", "limb", "score", "cost D");
  for (std::size_t limb : order) {
    std::printf("%-18.*s %7.3f %9.4f\n", static_cast<int>(limbName(limb).size()),
                limbName(limb).data(), static_cast<double>(r.limbScores[limb]),
                static_cast<double>(r.jointCosts[limbChild(limb)]));
  }
}

// Repetitions and range of motion (core/repetitions.hpp), where the expert's recording has any.
struct Repetitions {
  RepetitionModel model;
  RecordingRepetitions user;
};

std::optional<Repetitions> repetitionsOf(std::span<const Skeleton> expert,
                                         std::span<const Skeleton> user) {
  auto model = expertRepetitions(expert);
  if (!model) return std::nullopt;
  auto counted = countRepetitions(*model, user);
  if (!counted) return std::nullopt;
  return Repetitions{std::move(*model), std::move(*counted)};
}

void printRepetitionsText(const std::optional<Repetitions>& reps) {
  if (!reps) {
    std::printf("\nrepetitions: none found in the expert's recording\n");
    return;
  }
  std::printf("\nrepetitions %zu of %zu\n", reps->user.count, reps->model.repetitions());
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    if (!reps->model.worked[a]) continue;
    std::printf("%-26.*s %6.1f deg of %6.1f\n", int(motionAngleName(a).size()),
                motionAngleName(a).data(), double(reps->user.meanRange[a]),
                double(reps->model.target[a]));
  }
}

void addRepetitionsJson(JsonWriter& j, const std::optional<Repetitions>& reps) {
  if (!reps) {
    j.key("reps").value(0).key("reps_target").value(0);  // the expert does not repeat a movement
    j.key("rom").beginObject().endObject();
    return;
  }
  j.key("reps").value(reps->user.count).key("reps_target").value(reps->model.repetitions());
  j.key("rom").beginObject();
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    if (!reps->model.worked[a]) continue;
    j.key(motionAngleName(a)).beginObject();
    j.key("reached").value(double(reps->user.meanRange[a]), 1);
    j.key("target").value(double(reps->model.target[a]), 1);
    j.key("per_repetition").beginArray();
    for (const RepetitionRange& r : reps->user.repetitions) j.value(double(r.range[a]), 1);
    j.endArray().endObject();
  }
  j.endObject();
}

void printJson(const GradeResult& r, GradingMethod method, const std::optional<Repetitions>& reps) {
  JsonWriter j;
  j.beginObject().key("session_cost").value(double(r.sessionCost)).key("frames").value(r.frames);
  j.key("take").value(r.take + 1);
  j.key("method").value(method == GradingMethod::Paper ? "paper" : "product");
  j.key("open_session_cost").value(double(r.openSessionCost));
  j.key("joints").beginObject();
  for (std::size_t i = 0; i < kJointCount; ++i) j.key(jointName(i)).value(double(r.jointCosts[i]));
  j.endObject().key("limbs").beginObject();
  for (std::size_t k = 0; k < kLimbCount; ++k) j.key(limbName(k)).value(double(r.limbScores[k]));
  j.endObject();
  addRepetitionsJson(j, reps);
  j.endObject();
  std::printf("%s\n", j.str().c_str());
}

}  // namespace

int runScore(std::span<const std::string_view> argv) {
  CommandLine line("score", "Grades one skeleton recording against an expert's.");
  std::string expertPath, userPath;
  std::vector<std::string> takePaths;
  std::optional<std::string> windowText, formatText, methodText;
  bool json = false;
  line.requiredValue("expert", "FILE", expertPath, "the expert's recording")
      .values("take", "FILE", takePaths,
              "another take of the expert (repeatable): the user is graded against the nearest")
      .requiredValue("user", "FILE", userPath, "the user's recording")
      .value("window", "W", windowText,
             "a DTW band of W expert frames around the best match (default: full width)")
      .value("format", "csv|kinect-v1|kinect-v2", formatText,
             "the recordings' format (default: detected)")
      .value("method", "paper|product", methodText, "the grading (default product)")
      .flag("json", json, "print JSON")
      .notes(kNotes);
  if (auto exit = line.parse(argv)) return *exit;
  std::optional<SkeletonFormat> format;
  if (auto& f = formatText) {
    format = formatByName(*f);
    if (!format) {
      return line.usageError("unknown --format '" + *f + "' (csv, kinect-v1, kinect-v2)");
    }
  }
  GradingOptions options;
  if (auto& w = windowText) {
    auto n = parseNumber(*w, "--window");
    if (!n || *n < 1 || *n != static_cast<double>(static_cast<std::size_t>(*n))) {
      return line.usageError("--window must be a whole number of frames >= 1");
    }
    options.window = static_cast<std::size_t>(*n);
  }
  if (auto& m = methodText) {
    if (*m != "paper" && *m != "product") {
      return line.usageError("unknown --method '" + *m + "' (paper, product)");
    }
    options.method = *m == "paper" ? GradingMethod::Paper : GradingMethod::Product;
    if (options.method == GradingMethod::Paper) options.nu = paperSensitivity();
  }

  std::vector<std::vector<Skeleton>> takes;
  takePaths.insert(takePaths.begin(), expertPath);
  for (const std::string& path : takePaths) {
    auto take = loadRecording(path, format);
    if (!take) {
      std::fprintf(stderr, "tandem score: %s\n", take.error().message.c_str());
      return kExitBadInput;
    }
    takes.push_back(std::move(*take));
  }
  auto user = loadRecording(userPath, format);
  if (!user) {
    std::fprintf(stderr, "tandem score: %s\n", user.error().message.c_str());
    return kExitBadInput;
  }
  auto result = gradeAgainstTakes(takes, *user, options);
  if (!result) {
    std::fprintf(stderr, "tandem score: %s\n", result.error().message.c_str());
    return result.error().code == ErrorCode::BadInput || result.error().code == ErrorCode::Refused
               ? kExitBadInput
               : kExitFailure;
  }
  const auto reps = repetitionsOf(takes[result->take], *user);
  if (json) {
    printJson(*result, options.method, reps);
  } else {
    printText(*result, takes[result->take].size(), options.window, options.method);
    if (takes.size() > 1) {
      std::printf("\nnearest take: %s (%zu of %zu)\n", takePaths[result->take].c_str(),
                  result->take + 1, takes.size());
    }
    printRepetitionsText(reps);
  }
  return kExitOk;
}

}  // namespace tandem::cli
