// tandem score --expert FILE [--take FILE]... --user FILE [--window W] [--format F]
// [--method paper|product] [--json] Grades one skeleton recording against another through the
// live system's body frame and grading path (SPEC §7); with more takes of the expert, against
// each: the session cost their mean, the limb scores the nearest's (gradeAgainstTakes). --method product (the default) is the product's grading (SPEC §7.1:
// the session cost closed at the expert's end); --method paper is SPEC §7's literal formulas.

#include <cstdio>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/score_report.hpp"
#include "io/recording_input.hpp"
#include "core/coaching/session_score.hpp"

namespace tandem::cli {
namespace {

constexpr std::string_view kNotes =
    "--method product (the default) closes the session cost at the expert's end (SPEC 7.1);\n"
    "--method paper is SPEC 7's literal formulas.";

}  // namespace

int runScore(std::span<const std::string_view> argv) {
  CommandLine line("score", "Grades one skeleton recording against an expert's.");
  std::string expertPath, userPath;
  std::vector<std::string> takePaths;
  std::optional<std::string> formatText, methodText;
  std::optional<long long> window;
  bool json = false;
  line.requiredValue("expert", "FILE", expertPath, "the expert's recording")
      .values("take", "FILE", takePaths,
              "another take of the expert (repeatable): the cost is the mean over the takes")
      .requiredValue("user", "FILE", userPath, "the user's recording")
      .whole("window", "W", window,
             "a DTW band of W expert frames around the best match (default: full width)", 1,
             1'000'000'000)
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
  options.window = static_cast<std::size_t>(window.value_or(0));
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
    auto take = io::loadRecording(path, format);
    if (!take) {
      std::fprintf(stderr, "tandem score: %s\n", take.error().message.c_str());
      return kExitBadInput;
    }
    takes.push_back(std::move(*take));
  }
  auto user = io::loadRecording(userPath, format);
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
    // The score's yardstick (SPEC §7.2), for the product's grading only.
    auto still = options.method == GradingMethod::Product
                     ? coaching::scoreYardstick(takes, options.nu)
                     : Result<float>(-1.0f);
    printScoreJson(*result, options.method, reps, still ? *still : -1.0f);
  } else {
    printScoreText(*result, takes[result->take].size(), options.window, options.method);
    if (takes.size() > 1) {
      std::printf("\nnearest take: %s (%zu of %zu)\n", takePaths[result->take].c_str(),
                  result->take + 1, takes.size());
    }
    printRepetitionsText(reps);
  }
  return kExitOk;
}

}  // namespace tandem::cli
