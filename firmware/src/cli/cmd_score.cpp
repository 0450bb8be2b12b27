// tandem score --expert FILE --user FILE [--window W] [--format F] [--json]
// Grades one skeleton recording against another through the live system's body frame and
// grading path (SPEC §7).

#include <algorithm>
#include <array>
#include <cstdio>
#include <numeric>

#include "cli/args.hpp"
#include "cli/command.hpp"
#include "cli/json.hpp"
#include "cli/recording_input.hpp"
#include "core/grading.hpp"

namespace tandem::cli {
namespace {

constexpr std::string_view kUsage =
    "usage: tandem score --expert FILE --user FILE [--window W] [--format csv|kinect-v1|kinect-v2] "
    "[--json]\n";

void printText(const GradeResult& r, std::size_t expertFrames, std::size_t window) {
  std::printf("session cost %.4f over %zu user frames against %zu expert frames (%s)\n",
              static_cast<double>(r.sessionCost), r.frames, expertFrames,
              window ? ("window " + std::to_string(window)).c_str() : "full width");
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

void printJson(const GradeResult& r) {
  JsonWriter j;
  j.beginObject().key("session_cost").value(double(r.sessionCost)).key("frames").value(r.frames);
  j.key("joints").beginObject();
  for (std::size_t i = 0; i < kJointCount; ++i) j.key(jointName(i)).value(double(r.jointCosts[i]));
  j.endObject().key("limbs").beginObject();
  for (std::size_t k = 0; k < kLimbCount; ++k) j.key(limbName(k)).value(double(r.limbScores[k]));
  j.endObject().endObject();
  std::printf("%s\n", j.str().c_str());
}

}  // namespace

int runScore(std::span<const std::string_view> argv) {
  static constexpr std::array<std::string_view, 4> kValues = {"expert", "user", "window", "format"};
  static constexpr std::array<std::string_view, 2> kFlags = {"json", "help"};
  auto args = Args::parse(argv, kValues, kFlags);
  if (!args) {
    std::fprintf(stderr, "tandem score: %s\n%.*s", args.error().message.c_str(),
                 static_cast<int>(kUsage.size()), kUsage.data());
    return kExitBadInput;
  }
  if (args->flag("help")) {
    std::printf("%.*s", static_cast<int>(kUsage.size()), kUsage.data());
    return kExitOk;
  }
  const auto expertPath = args->value("expert"), userPath = args->value("user");
  if (!expertPath || !userPath || !args->positionals().empty()) {
    std::fprintf(stderr, "tandem score: --expert and --user are required\n%.*s",
                 static_cast<int>(kUsage.size()), kUsage.data());
    return kExitBadInput;
  }
  std::optional<SkeletonFormat> format;
  if (auto f = args->value("format")) {
    format = formatByName(*f);
    if (!format) {
      std::fprintf(stderr, "tandem score: unknown --format '%s' (csv, kinect-v1, kinect-v2)\n",
                   f->c_str());
      return kExitBadInput;
    }
  }
  GradingOptions options;
  if (auto w = args->value("window")) {
    auto n = parseNumber(*w, "--window");
    if (!n || *n < 1 || *n != static_cast<double>(static_cast<std::size_t>(*n))) {
      std::fprintf(stderr, "tandem score: --window must be a whole number of frames >= 1\n");
      return kExitBadInput;
    }
    options.window = static_cast<std::size_t>(*n);
  }

  auto expert = loadRecording(*expertPath, format);
  if (!expert) {
    std::fprintf(stderr, "tandem score: %s\n", expert.error().message.c_str());
    return kExitBadInput;
  }
  auto user = loadRecording(*userPath, format);
  if (!user) {
    std::fprintf(stderr, "tandem score: %s\n", user.error().message.c_str());
    return kExitBadInput;
  }
  auto result = gradeRecording(*expert, *user, options);
  if (!result) {
    std::fprintf(stderr, "tandem score: %s\n", result.error().message.c_str());
    return result.error().code == ErrorCode::BadInput || result.error().code == ErrorCode::Refused
               ? kExitBadInput
               : kExitFailure;
  }
  if (args->flag("json")) {
    printJson(*result);
  } else {
    printText(*result, expert->size(), options.window);
  }
  return kExitOk;
}

}  // namespace tandem::cli
