// tandem simulate: the virtual Kinect to files (SPEC §3.2): depth and colour images, the truth
// and the SDK-like skeleton per sensor (simulate/simulation_files.hpp names the files).

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "simulate/simulation_files.hpp"
#include "virtual_kinect/bvh.hpp"

namespace tandem::cli {

namespace {

using namespace tandem::virt;

void printList() {
  std::printf("exercises:");
  for (Exercise e : kExercises)
    std::printf(" %.*s", static_cast<int>(exerciseName(e).size()), exerciseName(e).data());
  std::printf("\nsensors:");
  for (std::string_view n : placementNames())
    std::printf(" %.*s", static_cast<int>(n.size()), n.data());
  std::printf("\n");
}

void printWritten(const simulate::SimulationRequest& r, const std::string& what,
                  const PersonVariation& person) {
  std::printf(
      "simulated %s: %llu frames at 30 Hz (%.2f s), person seed %llu, stature %.2f m, breadth "
      "%.2f\n",
      what.c_str(), static_cast<unsigned long long>(r.frames), static_cast<double>(r.frames) / 30.0,
      static_cast<unsigned long long>(r.seed), static_cast<double>(person.shape.stature),
      static_cast<double>(person.shape.breadth));
  const std::string last = simulate::frameName(r.frames - 1);
  for (const Placement& p : r.placements) {
    const std::string dir = (r.out / p.name).string();
    if (r.images) {
      std::printf("  %s/depth/000000.png .. %s (16-bit mm)\n", dir.c_str(), last.c_str());
      std::printf("  %s/color/000000.png .. %s (false colour%s)\n", dir.c_str(), last.c_str(),
                  r.overlay ? ", true skeleton overlaid" : "");
      if (r.raw)
        std::printf("  %s/raw/000000.png .. %s (11-bit disparity, 2047 = none)\n", dir.c_str(),
                    last.c_str());
    }
    std::printf("  %s/truth.csv (true joints, sensor frame, visibility)\n", dir.c_str());
    std::printf("  %s/skeleton.csv (SDK-like skeleton, tandem CSV)\n", dir.c_str());
  }
  std::printf("  %s (true joints, room frame)\n", (r.out / "truth.csv").c_str());
  if (r.performance)
    std::printf("  %s (true repetitions and joint angles)\n", (r.out / "truth.json").c_str());
}

}  // namespace

int runSimulate(std::span<const std::string_view> args) {
  CommandLine command("simulate", "The virtual Kinect to files: depth, colour, truth, skeletons.");
  std::optional<std::string> exerciseText, sensorsText, outDir, bvhPath;
  std::optional<double> seconds, stature, breadth, skew;
  std::optional<long long> seed;
  bool mistake = false, list = false, overlay = false, rawImages = false, skeletonOnly = false;
  command.value("exercise", "NAME", exerciseText, "the exercise (--list names them)")
      .flag("mistake", mistake, "the exercise's typical mistake")
      .value("sensors", "front,left45", sensorsText,
             "the sensors, each a placement name or x,y,z,yaw,pitch (default front,left45)")
      .number("seconds", "N", seconds, "how long (default: one cycle of the exercise)", -1e9, 600)
      .whole("seed", "S", seed, "which virtual person (default 1)", 0, 1'000'000'000'000'000)
      .number("stature", "M", stature, "the person's stature, 1.40-2.10 m", 1.4, 2.1)
      .number("breadth", "B", breadth, "the person's breadth, 0.7-1.4", 0.7, 1.4)
      .number("skew-us", "US", skew, "sensor k's timestamps offset by k times US microseconds",
              -1e6, 1e6)
      .value("bvh", "FILE", bvhPath, "a BVH motion instead of an exercise")
      .flag("overlay", overlay, "draw the true skeleton on the colour images")
      .flag("raw", rawImages, "also write the 11-bit disparity images")
      .flag("skeleton-only", skeletonOnly, "write no image")
      .value("out", "DIR", outDir, "the folder (required)")
      .flag("list", list, "name the exercises and sensor placements")
      .notes(
          "sensors: a placement name or x,y,z,yaw,pitch (metres, degrees; yaw = azimuth around\n"
          "the person, 0 = in front of them, 90 = to their left)");
  if (auto exit = command.parse(args)) return *exit;
  const auto bad = [&](const std::string& msg) { return command.usageError(msg); };
  if (list) {
    printList();
    return kExitOk;
  }
  if (!outDir) return bad("--out DIR is required");
  simulate::SimulationRequest request;
  request.seed = static_cast<std::uint64_t>(seed.value_or(1));
  PersonVariation person = PersonVariation::fromSeed(request.seed);
  if (stature) person.shape.stature = static_cast<float>(*stature);
  if (breadth) person.shape.breadth = static_cast<float>(*breadth);

  double cycle = 10.0;
  std::string what;
  if (bvhPath) {
    std::ifstream f(*bvhPath, std::ios::binary);
    if (!f) return bad("cannot read " + *bvhPath);
    std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    auto bvh = parseBvh(text);
    if (!bvh) return bad(bvh.error().message);
    auto m = BvhMotion::create(*bvh, person.shape);
    if (!m) return bad(m.error().message);
    cycle = m->durationSeconds();
    request.motion = std::make_shared<BvhMotion>(std::move(*m));
    what = "BVH " + *bvhPath;
  } else {
    if (!exerciseText) return bad("--exercise NAME (or --bvh FILE) is required; --list names them");
    const auto ex = exerciseByName(*exerciseText);
    if (!ex) return bad("unknown exercise '" + *exerciseText + "'; --list names them");
    auto perf = std::make_shared<Performance>(exerciseClip(*ex, mistake), person);
    cycle = perf->cycleWallSeconds();
    request.motion = perf;
    request.performance = perf;
    request.exercise = *exerciseText;
    request.mistake = mistake;
    what = *exerciseText + (mistake ? " (mistake)" : "");
  }
  const double duration = seconds.value_or(-1) > 0 ? *seconds : cycle;
  request.frames = static_cast<std::uint64_t>(std::llround(duration * 30.0));
  if (request.frames == 0) return bad("--seconds gives no frame");
  auto placements = parsePlacements(sensorsText.value_or("front,left45"));
  if (!placements) return bad(placements.error().message);
  request.placements = std::move(*placements);
  request.skewUs = static_cast<std::int64_t>(skew.value_or(0));
  request.images = !skeletonOnly;
  request.overlay = overlay;
  request.raw = rawImages;
  request.out = *outDir;
  if (auto r = simulate::writeSimulation(request); !r) {
    std::fprintf(stderr, "tandem simulate: %s\n", r.error().message.c_str());
    return kExitFailure;
  }
  printWritten(request, what, person);
  return kExitOk;
}

}  // namespace tandem::cli
