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

void printJson(const GradeResult& r, GradingMethod method) {
  JsonWriter j;
  j.beginObject().key("session_cost").value(double(r.sessionCost)).key("frames").value(r.frames);
  j.key("take").value(r.take + 1);
  j.key("method").value(method == GradingMethod::Paper ? "paper" : "product");
  j.key("open_session_cost").value(double(r.openSessionCost));
  j.key("joints").beginObject();
  for (std::size_t i = 0; i < kJointCount; ++i) j.key(jointName(i)).value(double(r.jointCosts[i]));
  j.endObject().key("limbs").beginObject();
  for (std::size_t k = 0; k < kLimbCount; ++k) j.key(limbName(k)).value(double(r.limbScores[k]));
  j.endObject().endObject();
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
  if (json) {
    printJson(*result, options.method);
  } else {
    printText(*result, takes[result->take].size(), options.window, options.method);
    if (takes.size() > 1) {
      std::printf("\nnearest take: %s (%zu of %zu)\n", takePaths[result->take].c_str(),
                  result->take + 1, takes.size());
    }
  }
  return kExitOk;
}

}  // namespace tandem::cli
