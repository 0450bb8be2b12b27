// tandem eval tracking: body tracking against the virtual Kinect's truth, one sensor or two
// (eval/virtual_tracking.hpp), or on real depth against the Kinect SDK's skeleton
// (eval/tracking_real.hpp).

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/tracking_plot.hpp"
#include "cli/tracking_report.hpp"

namespace tandem::cli {

namespace {

// "all" or exercise names separated by commas; nullopt names the first unknown one in `unknown`.
std::optional<std::vector<virt::Exercise>> exercisesNamed(const std::string& text,
                                                          std::string& unknown) {
  if (text == "all") return std::vector<virt::Exercise>(virt::kExercises.begin(), virt::kExercises.end());
  std::vector<virt::Exercise> out;
  for (std::size_t pos = 0; pos <= text.size();) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    unknown = text.substr(pos, comma - pos);
    const auto ex = virt::exerciseByName(unknown);
    if (!ex) return std::nullopt;
    out.push_back(*ex);
    pos = comma + 1;
  }
  return out;
}

int runRealTracking(const std::string& dir, const std::vector<int>& subjects,
                    const std::vector<int>& actions, bool json) {
  auto sequences = eval::listUtdMhad(dir, subjects, actions);
  if (!sequences) {
    std::fprintf(stderr, "tandem eval tracking: --real: %s\n", sequences.error().message.c_str());
    return kExitBadInput;
  }
  if (sequences->empty()) {
    std::fprintf(stderr, "tandem eval tracking: --real: no aA_sS_tT sequences%s in %s\n",
                 subjects.empty() && actions.empty() ? "" : " of those subjects and actions",
                 dir.c_str());
    return kExitBadInput;
  }
  auto report = eval::evaluateRealTracking(*sequences);
  if (!report) {
    std::fprintf(stderr, "tandem eval tracking: --real: %s\n", report.error().message.c_str());
    return kExitFailure;
  }
  printRealTracking(*report, json);
  return kExitOk;
}

}  // namespace

int runEvalTracking(std::span<const std::string_view> args) {
  CommandLine line("eval tracking",
                   "Body tracking against the virtual Kinect's truth, one sensor or two.");
  std::optional<std::string> exercisesText, sensorsOption, plotPath, resolutionText, realDir;
  std::optional<long long> people;
  std::optional<double> seconds;
  std::vector<int> subjects, actions;
  bool json = false, personOnly = false;
  line.value("exercises", "all|NAME,...", exercisesText, "which exercises (default all)")
      .value("sensors", "front|front,left45", sensorsOption, "one sensor or two (default front)")
      .whole("people", "N", people, "how many of the three virtual people (default 3)", 1, 3)
      .number("seconds", "S", seconds,
              "seconds per performance, 3..120 (default one cycle, at most 20)", 3, 120)
      .value("resolution", "WxH", resolutionText,
             "the depth image's size, 160x120..1280x960 (default 640x480)")
      .flag("background-removed", personOnly,
            "the depth outside the person reads 0, as in recordings cut to the person")
      .flag("json", json, "print JSON")
      .value("plot", "FILE.png", plotPath, "plot one sensor against two (needs front,left45)")
      .value("real", "DIR", realDir,
             "instead, real depth against the Kinect SDK's skeleton: a UTD-MHAD folder "
             "(aA_sS_tT/depth, reference.txt; e.g. ../shared/data/utd-mhad)")
      .wholeList("subjects", "N,...", subjects, "with --real: only these subjects (default all)",
                 1, 99)
      .wholeList("actions", "N,...", actions,
                 "with --real: only these actions, 1..27 (default all)", 1, 99)
      .notes(
          "The people: 1.58 m slim facing the sensor, 1.76 m average turned 30 degrees to their\n"
          "left, 1.92 m broad turned 40 degrees to their right. Per exercise and per joint: mean\n"
          "error of the joints visible to the front sensor, the share of them within 10 cm,\n"
          "hidden joints reported Tracked, visible joints not reported Tracked, Tracked joints\n"
          "within 10 cm, time per frame. With front,left45 also the fused skeleton's error\n"
          "against the front sensor alone.\n"
          "With --real DIR: per joint the share within 10 cm of the SDK's joint, the median\n"
          "error and the signed mean offset in the body frame with its spread; per action and\n"
          "per subject the share of all joints; the joints' frame-to-frame noise (jitter) over "
          "each first second.");
  if (auto exit = line.parse(args)) return *exit;
  const auto bad = [&](const std::string& msg) { return line.usageError(msg); };
  if ((!subjects.empty() || !actions.empty()) && !realDir)
    return bad("--subjects and --actions go with --real");
  if (realDir) return runRealTracking(*realDir, subjects, actions, json);

  eval::VirtualTrackingOptions options;
  std::string unknown;
  auto exercises = exercisesNamed(exercisesText.value_or("all"), unknown);
  if (!exercises)
    return bad("unknown exercise '" + unknown + "' (tandem simulate --list names them)");
  options.exercises = std::move(*exercises);
  const std::string sensorsText = sensorsOption.value_or("front");
  if (sensorsText != "front" && sensorsText != "front,left45")
    return bad("--sensors is front or front,left45");
  options.twoSensors = sensorsText == "front,left45";
  options.people = static_cast<std::size_t>(people.value_or(3));
  options.seconds = seconds.value_or(-1);
  options.input.personOnly = personOnly;
  if (auto& r = resolutionText) {
    int w = 0, h = 0;
    char rest = 0;
    if (std::sscanf(r->c_str(), "%dx%d%c", &w, &h, &rest) != 2 || w < 160 || w > 1280 ||
        h < 120 || h > 960)
      return bad("--resolution is WxH, 160x120..1280x960, e.g. 320x240");
    options.input.width = w;
    options.input.height = h;
  }
  if (plotPath && !options.twoSensors)
    return bad("--plot compares one sensor with two: give --sensors front,left45");

  auto report = eval::evaluateVirtualTracking(options);
  if (!report) {
    std::fprintf(stderr, "tandem eval tracking: %s\n", report.error().message.c_str());
    return kExitFailure;
  }
  printVirtualTracking(*report, options, json);
  if (plotPath) {
    std::array<float, kJointCount> single{}, fused{};
    for (std::size_t k = 0; k < kJointCount; ++k) {
      const eval::JointStats& s = report->joints[k];
      single[k] = s.compared ? static_cast<float>(s.singleError / static_cast<double>(s.compared)) : 0.0f;
      fused[k] = s.compared ? static_cast<float>(s.fusedError / static_cast<double>(s.compared)) : 0.0f;
    }
    if (auto r = plotJointErrors(*plotPath, single, fused); !r) {
      std::fprintf(stderr, "tandem eval tracking: --plot: %s\n", r.error().message.c_str());
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace tandem::cli
