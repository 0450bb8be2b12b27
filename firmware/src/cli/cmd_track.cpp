// tandem track: body tracking (SPEC §4) over a folder of 16-bit PNG depth frames in millimetres
// (NNNNNN.png, as `tandem simulate` writes), one skeleton CSV row per frame in file order.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/json.hpp"
#include "core/skeleton_text.hpp"
#include "core/tracking/body_tracker.hpp"
#include "io/depth_frames.hpp"
#include "io/png_read.hpp"

namespace tandem::cli {

namespace {

namespace fs = std::filesystem;

int bad(const std::string& msg) {
  std::fprintf(stderr, "tandem track: %s\n", msg.c_str());
  return kExitBadInput;
}

}  // namespace

int runTrack(std::span<const std::string_view> args) {
  CommandLine line("track", "Body tracking over a folder of depth PNGs, to a skeleton CSV.");
  std::string dir;
  std::optional<std::string> outPath, jointsText;
  std::vector<double> intrinsics;
  bool json = false;
  line.requiredValue("depth", "DIR", dir, "the NNNNNN.png depth frames (16-bit grey, mm, 0 = none)")
      .numberList("intrinsics", "fx,fy,cx,cy", intrinsics,
                  "the camera (default: the Kinect v1's, f = 575.8 px at 640x480, centre in the "
                  "middle, scaled to the image width)",
                  4)
      .value("out", "FILE.csv", outPath, "where the skeleton CSV goes (default standard output)")
      .value("joints", "sdk|model", jointsText,
             "where the joints lie: as the Kinect SDK reports them (default), or the body "
             "model's joint centres (as the virtual Kinect's truth and the shipped routines)")
      .flag("json", json, "print a summary as JSON")
      .notes(
          "Tracks the 20 Kinect v1 joints in every frame, in file order; the image size comes\n"
          "from the files.");
  if (auto exit = line.parse(args)) return *exit;
  auto listed = io::listDepthFrames(dir);
  if (!listed) return bad(listed.error().message);
  const std::vector<fs::path>& files = *listed;
  if (files.empty()) return bad(dir + ": no NNNNNN.png depth frames");

  io::Gray16Image image;
  if (auto r = io::readPngGray16(files.front().string(), image); !r) return bad(r.error().message);
  Intrinsics in;
  in.width = image.width;
  in.height = image.height;
  // The Kinect v1's focal length (protocol facts §4.3) scaled to the image's width.
  const float scale = static_cast<float>(image.width) / 640.0f;
  in.fx = in.fy = 575.8f * scale;
  in.cx = (static_cast<float>(image.width) - 1.0f) * 0.5f;
  in.cy = (static_cast<float>(image.height) - 1.0f) * 0.5f;
  if (!intrinsics.empty()) {
    if (intrinsics.size() != 4) return line.usageError("--intrinsics wants exactly fx,fy,cx,cy");
    if (!(intrinsics[0] > 1 && intrinsics[1] > 1))
      return line.usageError("--intrinsics: fx and fy must be positive");
    in.fx = static_cast<float>(intrinsics[0]);
    in.fy = static_cast<float>(intrinsics[1]);
    in.cx = static_cast<float>(intrinsics[2]);
    in.cy = static_cast<float>(intrinsics[3]);
  }
  tracking::TrackerConfig config;
  config.intrinsics = in;
  const std::string joints = jointsText.value_or("sdk");
  if (joints != "sdk" && joints != "model") return line.usageError("--joints is sdk or model");
  config.joints =
      joints == "sdk" ? tracking::JointDefinition::KinectSdk : tracking::JointDefinition::Model;
  auto tracker = tracking::BodyTracker::create(config);
  if (!tracker) return bad(tracker.error().message);

  std::vector<Skeleton> out;
  out.reserve(files.size());
  std::size_t withPerson = 0, trackedJoints = 0;
  double seconds = 0;
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (k > 0) {
      if (auto r = io::readPngGray16(files[k].string(), image); !r) return bad(r.error().message);
    }
    if (image.width != in.width || image.height != in.height)
      return bad(files[k].string() + ": size " + std::to_string(image.width) + "x" +
                 std::to_string(image.height) + " differs from the first frame's");
    DepthFrameView view{image.pixels, in, static_cast<std::int64_t>(k) * 33'333,
                        static_cast<std::uint32_t>(k)};
    const auto t0 = std::chrono::steady_clock::now();
    Skeleton s = tracker->track(view, std::nullopt);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.timestampUs = static_cast<std::int64_t>(k) * 33'333;
    if (tracker->diagnostics().personFound) ++withPerson;
    for (auto st : s.state) trackedJoints += st == TrackingState::Tracked;
    out.push_back(s);
  }
  const std::string csv = encodeTandemCsv(out);
  if (auto& o = outPath) {
    std::ofstream f(*o, std::ios::binary);
    f << csv;
    if (!f) {
      std::fprintf(stderr, "tandem track: cannot write %s\n", o->c_str());
      return kExitFailure;
    }
  } else if (!json) {
    std::fwrite(csv.data(), 1, csv.size(), stdout);
  }
  const double msPerFrame = 1000.0 * seconds / static_cast<double>(files.size());
  if (json) {
    JsonWriter j;
    j.beginObject();
    j.key("frames").value(files.size());
    j.key("width").value(in.width);
    j.key("height").value(in.height);
    j.key("frames_with_person").value(withPerson);
    j.key("tracked_joint_share")
        .value(static_cast<double>(trackedJoints) /
               static_cast<double>(files.size() * kJointCount));
    j.key("stature_m").value(static_cast<double>(tracker->model().stature));
    j.key("ms_per_frame").value(msPerFrame);
    j.endObject();
    std::printf("%s\n", j.str().c_str());
  } else if (outPath) {
    std::printf(
        "tracked %zu frames (%dx%d): a person in %zu, %.1f %% of joints Tracked, %.2f ms a frame\n",
        files.size(), in.width, in.height, withPerson,
        100.0 * static_cast<double>(trackedJoints) /
            static_cast<double>(files.size() * kJointCount),
        msPerFrame);
  }
  return kExitOk;
}

}  // namespace tandem::cli
