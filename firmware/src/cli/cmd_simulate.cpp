// tandem simulate: the virtual Kinect to files (SPEC §3.2). For each sensor:
//   DIR/SENSOR/depth/NNNNNN.png   16-bit grey, millimetres (0 = no reading)
//   DIR/SENSOR/color/NNNNNN.png   false colour (near red .. far blue, black = no reading); with
//                                 --overlay the true skeleton drawn on it (green visible, red not)
//   DIR/SENSOR/truth.csv          true joints in that sensor's frame with visibility
//   DIR/SENSOR/skeleton.csv       the SDK-like skeleton, the project's skeleton CSV
//   DIR/SENSOR/raw/NNNNNN.png     with --raw: the 11-bit disparity values (2047 = no reading)
// and DIR/truth.csv, the true joints in the room frame; for an exercise DIR/truth.json, the true
// repetitions (whole cycles of the exercise) and joint angles (virtual_kinect/repetition_truth.hpp):
//   {"exercise", "mistake", "cycle_seconds", "repetitions", "repetition_frames": [[first, last]],
//    "rom": {angle: [range per repetition]}, "angles": {angle: [degrees per frame]}}

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/json.hpp"
#include "cli/number.hpp"
#include "core/colour_map.hpp"
#include "core/skeleton_text.hpp"
#include "display/png_writer.hpp"
#include "virtual_kinect/bvh.hpp"
#include "virtual_kinect/repetition_truth.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::cli {

namespace {

namespace fs = std::filesystem;
using namespace tandem::virt;

void falseColour(std::span<const std::uint16_t> mm, std::vector<std::uint8_t>& rgb) {
  for (std::size_t i = 0; i < mm.size(); ++i) {
    std::uint8_t r = 0, g = 0, b = 0;
    if (mm[i] != 0) {
      const float score = std::clamp((static_cast<float>(mm[i]) - 500.0f) / 3500.0f, 0.0f, 1.0f);
      const Rgb c = colourForScore(score);  // near red, far blue
      r = static_cast<std::uint8_t>(c.r * 255.0f);
      g = static_cast<std::uint8_t>(c.g * 255.0f);
      b = static_cast<std::uint8_t>(c.b * 255.0f);
    }
    rgb[3 * i] = r;
    rgb[3 * i + 1] = g;
    rgb[3 * i + 2] = b;
  }
}

void plot(std::vector<std::uint8_t>& rgb, int w, int h, int x, int y, std::uint8_t r,
          std::uint8_t g, std::uint8_t b) {
  if (x < 0 || y < 0 || x >= w || y >= h) return;
  const auto i = static_cast<std::size_t>(y * w + x) * 3;
  rgb[i] = r;
  rgb[i + 1] = g;
  rgb[i + 2] = b;
}

void drawOverlay(std::vector<std::uint8_t>& rgb, const Intrinsics& in, const FrameTruth& t) {
  for (std::size_t j = 1; j < kJointCount; ++j) {
    const auto p = static_cast<std::size_t>(kJointParent[j]);
    const float du = t.u[j] - t.u[p], dv = t.v[j] - t.v[p];
    const int n = static_cast<int>(std::max(std::fabs(du), std::fabs(dv))) + 1;
    for (int k = 0; k <= n; ++k) {
      const float a = static_cast<float>(k) / static_cast<float>(n);
      plot(rgb, in.width, in.height, static_cast<int>(t.u[p] + du * a),
           static_cast<int>(t.v[p] + dv * a), 255, 255, 255);
    }
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const bool vis = t.visible[j];
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx)
        plot(rgb, in.width, in.height, static_cast<int>(t.u[j]) + dx, static_cast<int>(t.v[j]) + dy,
             vis ? 0 : 255, vis ? 255 : 0, 0);
  }
}

std::string frameName(std::uint64_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06llu.png", static_cast<unsigned long long>(k));
  return buf;
}

void appendCoords(std::string& line, const Vec3& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f", static_cast<double>(p.x()),
                static_cast<double>(p.y()), static_cast<double>(p.z()));
  line += buf;
}

std::string truthHeader(bool withVisibility) {
  std::string h = "time_ms";
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const std::string n(jointName(j));
    h += "," + n + ".x," + n + ".y," + n + ".z";
    if (withVisibility) h += "," + n + ".visible";
  }
  return h + "\n";
}

std::string truthJson(const std::string& exercise, bool mistake, const RepetitionTruth& t) {
  JsonWriter j;
  j.beginObject().key("exercise").value(exercise).key("mistake").value(mistake ? 1 : 0);
  j.key("cycle_seconds").value(t.cycleSeconds, 3).key("repetitions").value(t.repetitions.size());
  j.key("repetition_frames").beginArray();
  for (const RepetitionRange& r : t.repetitions)
    j.beginArray().value(r.first).value(r.last).endArray();
  j.endArray().key("rom").beginObject();
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    j.key(motionAngleName(a)).beginArray();
    for (const RepetitionRange& r : t.repetitions) j.value(double(r.range[a]), 2);
    j.endArray();
  }
  j.endObject().key("angles").beginObject();
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    j.key(motionAngleName(a)).beginArray();
    for (const MotionAngles& m : t.angles) j.value(double(m[a]), 2);
    j.endArray();
  }
  j.endObject().endObject();
  return j.str() + "\n";
}

bool writeText(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  return static_cast<bool>(f);
}

}  // namespace

int runSimulate(std::span<const std::string_view> args) {
  CommandLine command("simulate", "The virtual Kinect to files: depth, colour, truth, skeletons.");
  std::optional<std::string> exerciseText, sensorsText, secondsText, seedText, statureText,
      breadthText, outDir, skewText, bvhPath;
  bool mistake = false, list = false, overlay = false, rawImages = false, skeletonOnly = false;
  command.value("exercise", "NAME", exerciseText, "the exercise (--list names them)")
      .flag("mistake", mistake, "the exercise's typical mistake")
      .value("sensors", "front,left45", sensorsText,
             "the sensors, each a placement name or x,y,z,yaw,pitch (default front,left45)")
      .value("seconds", "N", secondsText, "how long (default: one cycle of the exercise)")
      .value("seed", "S", seedText, "which virtual person (default 1)")
      .value("stature", "M", statureText, "the person's stature, 1.40-2.10 m")
      .value("breadth", "B", breadthText, "the person's breadth, 0.7-1.4")
      .value("skew-us", "US", skewText, "sensor k's timestamps offset by k times US microseconds")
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
    std::printf("exercises:");
    for (Exercise e : kExercises)
      std::printf(" %.*s", static_cast<int>(exerciseName(e).size()), exerciseName(e).data());
    std::printf("\nsensors:");
    for (std::string_view n : placementNames())
      std::printf(" %.*s", static_cast<int>(n.size()), n.data());
    std::printf("\n");
    return kExitOk;
  }
  if (!outDir) return bad("--out DIR is required");

  auto number = [&](const std::optional<std::string>& v, std::string_view key,
                    double fallback) -> Result<double> {
    if (!v) return fallback;
    return parseNumber(*v, "--" + std::string(key));
  };
  auto seed = number(seedText, "seed", 1);
  auto seconds = number(secondsText, "seconds", -1);
  auto skew = number(skewText, "skew-us", 0);
  if (!seed || !seconds || !skew)
    return bad((!seed ? seed : !seconds ? seconds : skew).error().message);
  if (*seed < 0 || *seed > 1e15 || std::floor(*seed) != *seed)
    return bad("--seed must be a whole number >= 0");
  if (*seconds > 600) return bad("--seconds must be at most 600");
  if (std::fabs(*skew) > 1e6) return bad("--skew-us must be within one second");

  PersonVariation person = PersonVariation::fromSeed(static_cast<std::uint64_t>(*seed));
  if (auto& s = statureText) {
    auto v = parseNumber(*s, "--stature");
    if (!v) return bad(v.error().message);
    if (*v < 1.4 || *v > 2.1) return bad("--stature must be within 1.40-2.10 m");
    person.shape.stature = static_cast<float>(*v);
  }
  if (auto& s = breadthText) {
    auto v = parseNumber(*s, "--breadth");
    if (!v) return bad(v.error().message);
    if (*v < 0.7 || *v > 1.4) return bad("--breadth must be within 0.7-1.4");
    person.shape.breadth = static_cast<float>(*v);
  }

  std::shared_ptr<const MotionSource> motion;
  std::shared_ptr<const Performance> performance;  // an exercise's, for truth.json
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
    motion = std::make_shared<BvhMotion>(std::move(*m));
    what = "BVH " + *bvhPath;
  } else {
    const auto& name = exerciseText;
    if (!name) return bad("--exercise NAME (or --bvh FILE) is required; --list names them");
    const auto ex = exerciseByName(*name);
    if (!ex) return bad("unknown exercise '" + *name + "'; --list names them");
    auto perf = std::make_shared<Performance>(exerciseClip(*ex, mistake), person);
    cycle = perf->cycleWallSeconds();
    motion = perf;
    performance = perf;
    what = *name + (mistake ? " (mistake)" : "");
  }
  const double duration = *seconds > 0 ? *seconds : cycle;
  const auto frames = static_cast<std::uint64_t>(std::llround(duration * 30.0));
  if (frames == 0) return bad("--seconds gives no frame");

  auto placements = parsePlacements(sensorsText.value_or("front,left45"));
  if (!placements) return bad(placements.error().message);

  ManualClock clock;
  VirtualRoom room(motion, clock);
  std::vector<std::unique_ptr<VirtualKinect>> sensors;
  for (std::size_t i = 0; i < placements->size(); ++i) {
    VirtualKinectOptions o;
    o.placement = (*placements)[i];
    o.seed = static_cast<std::uint64_t>(*seed) * 131 + i + 1;
    o.skewUs = static_cast<std::int64_t>(*skew) * static_cast<std::int64_t>(i);
    sensors.push_back(std::make_unique<VirtualKinect>(room, o));
  }

  const bool images = !skeletonOnly;
  const bool raw = images && rawImages;
  const fs::path root(*outDir);
  std::error_code ec;
  for (const auto& s : sensors) {
    const fs::path dir = root / s->placement().name;
    fs::create_directories(dir, ec);
    if (images) {
      fs::create_directories(dir / "depth", ec);
      fs::create_directories(dir / "color", ec);
      if (raw) fs::create_directories(dir / "raw", ec);
    }
    if (ec) {
      std::fprintf(stderr, "tandem simulate: cannot create %s: %s\n", dir.c_str(),
                   ec.message().c_str());
      return kExitFailure;
    }
  }

  std::vector<std::string> truthText(sensors.size());
  std::vector<std::int64_t> frameTimes;
  frameTimes.reserve(frames);
  std::vector<std::vector<Skeleton>> sdk(sensors.size());
  std::string roomText =
      "# tandem-virtual-truth 1\n# room frame: metres, +y up, +z the way the person faces at rest, "
      "+x their left\n" +
      truthHeader(false);
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const Placement& p = sensors[i]->placement();
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "# tandem-virtual-truth 1\n# sensor %s at %.3f,%.3f,%.3f yaw %.1f pitch %.1f; "
                  "Kinect skeleton space; visible = surface seen near the joint\n",
                  p.name.c_str(), static_cast<double>(p.position.x()),
                  static_cast<double>(p.position.y()), static_cast<double>(p.position.z()),
                  static_cast<double>(p.yawDeg), static_cast<double>(p.pitchDeg));
    truthText[i] = std::string(buf) + truthHeader(true);
    sdk[i].reserve(frames);
  }
  const Intrinsics in = kinectV1Intrinsics();
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(in.width * in.height * 3));
  for (std::uint64_t k = 0; k < frames; ++k) {
    for (std::size_t i = 0; i < sensors.size(); ++i) {
      VirtualKinect& s = *sensors[i];
      s.renderFrame(k);
      const FrameTruth& t = s.truth();
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3f", static_cast<double>(t.timestampUs) / 1000.0);
      std::string line = buf;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        appendCoords(line, t.sensor[j]);
        line += t.visible[j] ? ",1" : ",0";
      }
      truthText[i] += line + "\n";
      if (i == 0) {
        frameTimes.push_back(t.timestampUs);
        std::string r = buf;
        for (std::size_t j = 0; j < kJointCount; ++j) appendCoords(r, t.room[j]);
        roomText += r + "\n";
      }
      sdk[i].push_back(s.sdkSkeleton());
      if (images) {
        const fs::path dir = root / s.placement().name;
        const display::Size frameSize{in.width, in.height};
        auto d = display::writePngGray16((dir / "depth" / frameName(k)).string(), frameSize,
                                         s.renderer().millimetres());
        falseColour(s.renderer().millimetres(), rgb);
        if (overlay) drawOverlay(rgb, in, t);
        auto c =
            d ? display::writePngRgb8((dir / "color" / frameName(k)).string(), frameSize, rgb) : d;
        if (c && raw)
          c = display::writePngGray16((dir / "raw" / frameName(k)).string(), frameSize,
                                      s.renderer().raw());
        if (!c) {
          std::fprintf(stderr, "tandem simulate: %s\n", c.error().message.c_str());
          return kExitFailure;
        }
      }
    }
  }
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const fs::path dir = root / sensors[i]->placement().name;
    if (!writeText(dir / "truth.csv", truthText[i]) ||
        !writeText(dir / "skeleton.csv", encodeTandemCsv(sdk[i]))) {
      std::fprintf(stderr, "tandem simulate: cannot write into %s\n", dir.c_str());
      return kExitFailure;
    }
  }
  if (!writeText(root / "truth.csv", roomText)) {
    std::fprintf(stderr, "tandem simulate: cannot write %s\n", (root / "truth.csv").c_str());
    return kExitFailure;
  }
  if (performance &&
      !writeText(root / "truth.json", truthJson(*exerciseText, mistake,
                                                repetitionTruth(*performance, frameTimes)))) {
    std::fprintf(stderr, "tandem simulate: cannot write %s\n", (root / "truth.json").c_str());
    return kExitFailure;
  }
  std::printf(
      "simulated %s: %llu frames at 30 Hz (%.2f s), person seed %llu, stature %.2f m, breadth "
      "%.2f\n",
      what.c_str(), static_cast<unsigned long long>(frames), static_cast<double>(frames) / 30.0,
      static_cast<unsigned long long>(*seed), static_cast<double>(person.shape.stature),
      static_cast<double>(person.shape.breadth));
  for (const auto& s : sensors) {
    const fs::path dir = root / s->placement().name;
    if (images) {
      std::printf("  %s/depth/000000.png .. %s (16-bit mm)\n", dir.c_str(),
                  frameName(frames - 1).c_str());
      std::printf("  %s/color/000000.png .. %s (false colour%s)\n", dir.c_str(),
                  frameName(frames - 1).c_str(), overlay ? ", true skeleton overlaid" : "");
      if (raw)
        std::printf("  %s/raw/000000.png .. %s (11-bit disparity, 2047 = none)\n", dir.c_str(),
                    frameName(frames - 1).c_str());
    }
    std::printf("  %s/truth.csv (true joints, sensor frame, visibility)\n", dir.c_str());
    std::printf("  %s/skeleton.csv (SDK-like skeleton, tandem CSV)\n", dir.c_str());
  }
  std::printf("  %s (true joints, room frame)\n", (root / "truth.csv").c_str());
  if (performance)
    std::printf("  %s (true repetitions and joint angles)\n", (root / "truth.json").c_str());
  return kExitOk;
}

}  // namespace tandem::cli
