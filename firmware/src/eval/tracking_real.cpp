#include "eval/tracking_real.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/base/statistics.hpp"
#include "core/tracking/body_tracker.hpp"
#include "io/depth_frames.hpp"
#include "io/png_read.hpp"

namespace tandem::eval {

namespace {

namespace fs = std::filesystem;

// The SDK's projection at 320x240 (data/README.md): u = 160 + 285.63 x / z, v = 120 - 285.63 y / z.
Intrinsics utdMhadIntrinsics() {
  Intrinsics in;
  in.width = 320;
  in.height = 240;
  in.fx = in.fy = 285.63f;
  in.cx = 160.0f;
  in.cy = 120.0f;
  return in;
}

constexpr double kWithin = 0.10;          // the target's radius around the SDK's joint
constexpr std::size_t kStillFrames = 30;  // the first second at 30 Hz
constexpr std::size_t kMaxLag = 2;        // data/README.md: the streams may lie 1-2 frames apart

// UTD-MHAD's 27 actions (data/README.md), a1 first.
constexpr std::array<const char*, 27> kActionNames = {
    "swipe-left",   "swipe-right", "wave",         "clap",       "throw",        "arm-cross",
    "basketball",   "draw-x",      "circle-cw",    "circle-ccw", "triangle",     "bowling",
    "boxing",       "baseball",    "tennis-swing", "arm-curl",   "tennis-serve", "push",
    "knock",        "catch",       "pickup-throw", "jog",        "walk",         "sit-to-stand",
    "stand-to-sit", "lunge",       "squat",
};

// Our joint for each of the dataset's (its left is our right).
constexpr std::array<std::size_t, kJointCount> kExchanged = {
    0, 1, 2, 3, 8, 9, 10, 11, 4, 5, 6, 7, 16, 17, 18, 19, 12, 13, 14, 15,
};

bool parseName(const std::string& n, int& a, int& s, int& t) {
  char tail = 0;
  return std::sscanf(n.c_str(), "a%d_s%d_t%d%c", &a, &s, &t, &tail) == 3;
}

// The person's body frame from the SDK's skeleton: up along the spine, left from the hips and
// shoulders (ours, after the exchange), forward = left x up (towards the sensor).
Mat3 bodyFrame(const Skeleton& ref) {
  auto at = [&](Joint j) { return ref.position[index(j)]; };
  Vec3 up = (at(Joint::ShoulderCenter) - at(Joint::HipCenter)).normalized();
  if (!up.allFinite()) up = Vec3(0, 1, 0);
  Vec3 left =
      at(Joint::HipLeft) - at(Joint::HipRight) + at(Joint::ShoulderLeft) - at(Joint::ShoulderRight);
  left -= up * up.dot(left);
  left = left.norm() > 1e-6f ? Vec3(left.normalized()) : Vec3(up.unitOrthogonal());
  Mat3 r;
  r << left, up, left.cross(up);
  return r;
}

struct Accumulator {
  std::vector<float> errors;
  std::size_t within10 = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  void add(double e, const Vec3& bodyOffset) {
    errors.push_back(static_cast<float>(e));
    within10 += e < kWithin;
    const Eigen::Vector3d o = bodyOffset.cast<double>();
    sum += o;
    sum2 += o.cwiseProduct(o);
  }
  void add(const Accumulator& o) {
    errors.insert(errors.end(), o.errors.begin(), o.errors.end());
    within10 += o.within10;
    sum += o.sum;
    sum2 += o.sum2;
  }
  JointFigures figures() {
    JointFigures f;
    f.frames = errors.size();
    f.within10 = within10;
    if (errors.empty()) return f;
    f.medianErrorM = median(errors);
    const double n = static_cast<double>(errors.size());
    const Eigen::Vector3d m = sum / n;
    const Eigen::Vector3d var = (sum2 / n - m.cwiseProduct(m)).cwiseMax(0.0);
    f.meanOffsetM = m.cast<float>();
    f.offsetSpreadM = var.cwiseSqrt().cast<float>();
    return f;
  }
};

std::size_t streamLag(const std::vector<Skeleton>& tracked, const std::vector<Skeleton>& reference,
                      std::size_t n) {
  std::size_t best = 0;
  double bestError = 1e30;
  for (std::size_t lag = 0; lag <= kMaxLag && lag < n; ++lag) {
    double sum = 0;
    for (std::size_t k = lag; k < n; ++k)
      for (std::size_t j = 0; j < kJointCount; ++j)
        sum += std::min(0.3, static_cast<double>(
                                 (tracked[k].position[j] - reference[k - lag].position[j]).norm()));
    const double mean = sum / static_cast<double>((n - lag) * kJointCount);
    if (mean < bestError) {
      bestError = mean;
      best = lag;
    }
  }
  return best;
}

// Per joint, over frames 1..k-2, the squared deviations from the midpoint of the neighbouring
// frames, times 2/3: white noise of deviation sigma gives sigma^2 per frame (the deviation's
// variance is 1.5 sigma^2), smooth motion little (a hand accelerating at 10 m/s^2: 0.5 cm).
std::array<double, kJointCount> noiseSquares(const std::vector<Skeleton>& frames, std::size_t k) {
  std::array<double, kJointCount> squares{};
  for (std::size_t j = 0; j < kJointCount; ++j)
    for (std::size_t f = 1; f + 1 < k; ++f) {
      const Vec3 mid = 0.5f * (frames[f - 1].position[j] + frames[f + 1].position[j]);
      squares[j] += (2.0 / 3.0) * static_cast<double>((frames[f].position[j] - mid).squaredNorm());
    }
  return squares;
}

}  // namespace

bool isTorsoJoint(std::size_t j) {
  switch (static_cast<Joint>(j)) {
    case Joint::HipCenter:
    case Joint::Spine:
    case Joint::ShoulderCenter:
    case Joint::ShoulderLeft:
    case Joint::ShoulderRight:
    case Joint::HipLeft:
    case Joint::HipRight:
      return true;
    default:
      return false;
  }
}

bool isHandJoint(std::size_t j) {
  switch (static_cast<Joint>(j)) {
    case Joint::WristLeft:
    case Joint::HandLeft:
    case Joint::WristRight:
    case Joint::HandRight:
      return true;
    default:
      return false;
  }
}

Result<std::vector<RealSequence>> listUtdMhad(const std::string& dir,
                                              const std::vector<int>& subjects,
                                              const std::vector<int>& actions) {
  std::error_code ec;
  std::vector<RealSequence> out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_directory()) continue;
    RealSequence s;
    s.name = e.path().filename().string();
    if (!parseName(s.name, s.action, s.subject, s.trial)) continue;
    if (s.action < 1 || s.action > static_cast<int>(kActionNames.size())) continue;
    if (!subjects.empty() &&
        std::find(subjects.begin(), subjects.end(), s.subject) == subjects.end())
      continue;
    if (!actions.empty() && std::find(actions.begin(), actions.end(), s.action) == actions.end())
      continue;
    if (!fs::exists(e.path() / "reference.txt") || !fs::is_directory(e.path() / "depth")) continue;
    s.dir = e.path().string();
    out.push_back(std::move(s));
  }
  if (ec) return fail(ErrorCode::BadInput, "cannot list " + dir + ": " + ec.message());
  std::sort(out.begin(), out.end(), [](const RealSequence& a, const RealSequence& b) {
    return std::tie(a.action, a.subject, a.trial) < std::tie(b.action, b.subject, b.trial);
  });
  return out;
}

Result<std::vector<Skeleton>> readUtdMhadReference(const std::string& path) {
  std::ifstream f(path);
  if (!f) return fail(ErrorCode::BadInput, "cannot read " + path);
  std::vector<Skeleton> out;
  std::string row;
  std::size_t line = 0;
  while (std::getline(f, row)) {
    ++line;
    if (row.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream in(row);
    double frame = 0;
    std::array<float, 3 * kJointCount> v{};
    in >> frame;
    for (float& x : v) in >> x;
    if (!in || !std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); }))
      return fail(ErrorCode::BadInput,
                  path + ":" + std::to_string(line) + ": want the frame index and 60 coordinates");
    Skeleton s;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const std::size_t ours = kExchanged[j];
      s.position[ours] = Vec3(-v[3 * j], v[3 * j + 1], v[3 * j + 2]);
      s.state[ours] = TrackingState::Tracked;
    }
    out.push_back(s);
  }
  return out;
}

Result<RealTrackingReport> evaluateRealTracking(const std::vector<RealSequence>& sequences) {
  RealTrackingReport report;
  tracking::TrackerConfig config;
  config.intrinsics = utdMhadIntrinsics();
  config.joints = tracking::JointDefinition::KinectSdk;  // the reference is the SDK's
  auto created = tracking::BodyTracker::create(config);
  if (!created) return fail(created.error().code, created.error().message);
  tracking::BodyTracker& tracker = *created;
  std::array<Accumulator, kJointCount> joints;
  std::map<int, ShareFigures> actions, subjects;
  std::array<double, kJointCount> ours2{}, sdk2{};
  std::array<std::size_t, kJointCount> oursN{};
  io::Gray16Image image;
  std::vector<Skeleton> tracked;
  double seconds = 0;
  for (const RealSequence& seq : sequences) {
    auto reference = readUtdMhadReference(seq.dir + "/reference.txt");
    if (!reference) return fail(reference.error().code, reference.error().message);
    auto listed = io::listDepthFrames(seq.dir + "/depth");
    if (!listed) return std::unexpected(listed.error());
    const std::vector<fs::path>& files = *listed;
    const std::size_t n = std::min(files.size(), reference->size());
    tracker.reset();
    tracked.clear();
    ShareFigures& act = actions[seq.action];
    ShareFigures& sub = subjects[seq.subject];
    for (std::size_t k = 0; k < n; ++k) {
      if (auto r = io::readPngGray16(files[k].string(), image); !r)
        return fail(r.error().code, r.error().message);
      if (image.width != config.intrinsics.width || image.height != config.intrinsics.height)
        return fail(ErrorCode::BadInput, files[k].string() + ": not 320x240");
      const DepthFrameView view{image.pixels, config.intrinsics,
                                static_cast<std::int64_t>(k) * 33'333,
                                static_cast<std::uint32_t>(k)};
      const auto t0 = std::chrono::steady_clock::now();
      const Skeleton& s = tracker.track(view, std::nullopt);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      tracked.push_back(s);
    }
    // The SDK's skeleton stream lags the depth by up to kMaxLag frames, by sequence: the lag that
    // brings the two closest (mean error over every joint, each capped at 30 cm so that a lost
    // frame weighs no more than a bad one) is taken, and said.
    const std::size_t lag = streamLag(tracked, *reference, n);
    ++report.lagSequences[lag];
    for (std::size_t k = 0; k < n; ++k) {
      const Skeleton& s = tracked[k];
      for (std::size_t j = 0; j < kJointCount; ++j) {
        const double e = static_cast<double>((s.position[j] - (*reference)[k].position[j]).norm());
        report.sameIndex.within10 += e < kWithin;
        ++report.sameIndex.joints;
      }
      if (k < lag) continue;
      const Skeleton& ref = (*reference)[k - lag];
      const Mat3 body = bodyFrame(ref);
      for (std::size_t j = 0; j < kJointCount; ++j) {
        const Vec3 d = s.position[j] - ref.position[j];
        const double e = static_cast<double>(d.norm());
        joints[j].add(e, body.transpose() * d);
        const bool in = e < kWithin;
        act.within10 += in;
        sub.within10 += in;
        ++act.joints;
        ++sub.joints;
      }
    }
    // Jitter: the frame-to-frame noise over the first second (noiseSquares), ours and the SDK's.
    const std::size_t first = std::min(n, kStillFrames);
    if (first >= 3) {
      const auto ours = noiseSquares(tracked, first);
      const auto sdk = noiseSquares(*reference, first);
      for (std::size_t j = 0; j < kJointCount; ++j) {
        ours2[j] += ours[j];
        sdk2[j] += sdk[j];
        oursN[j] += first - 2;
      }
      ++report.jitter.sequences;
    }
    ++report.sequences;
    report.frames += n;
  }
  Accumulator all;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    all.add(joints[j]);
    report.joints[j] = joints[j].figures();
  }
  report.all = all.figures();
  for (auto& [a, f] : actions) {
    f.name = "a" + std::to_string(a) + " " + kActionNames[static_cast<std::size_t>(a - 1)];
    report.actions.push_back(f);
  }
  for (auto& [s, f] : subjects) {
    f.name = "subject " + std::to_string(s);
    report.subjects.push_back(f);
  }
  report.msPerFrame = report.frames ? 1000.0 * seconds / static_cast<double>(report.frames) : 0.0;
  JitterFigures& jit = report.jitter;
  double t2 = 0, h2 = 0, st2 = 0, sh2 = 0;
  std::size_t tn = 0, hn = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    jit.jointM[j] = oursN[j] ? std::sqrt(ours2[j] / static_cast<double>(oursN[j])) : 0.0;
    jit.sdkJointM[j] = oursN[j] ? std::sqrt(sdk2[j] / static_cast<double>(oursN[j])) : 0.0;
    if (isTorsoJoint(j)) {
      t2 += ours2[j];
      st2 += sdk2[j];
      tn += oursN[j];
    }
    if (isHandJoint(j)) {
      h2 += ours2[j];
      sh2 += sdk2[j];
      hn += oursN[j];
    }
  }
  if (tn) {
    jit.torsoM = std::sqrt(t2 / static_cast<double>(tn));
    jit.sdkTorsoM = std::sqrt(st2 / static_cast<double>(tn));
  }
  if (hn) {
    jit.handsM = std::sqrt(h2 / static_cast<double>(hn));
    jit.sdkHandsM = std::sqrt(sh2 / static_cast<double>(hn));
  }
  return report;
}

}  // namespace tandem::eval
