#include "cli/tracking_report.hpp"

#include <cstdio>
#include <string>

#include "cli/json.hpp"

namespace tandem::cli {

namespace {

using eval::JointStats;

double ratio(std::size_t a, std::size_t b) {
  return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
}
double mean(double s, std::size_t n) {
  return n ? s / static_cast<double>(n) : 0.0;
}

void printStats(const char* label, const JointStats& s, double msPerFrame, bool two) {
  std::printf("%-16s %7.1f %8.1f %8.1f %8.1f %8.1f", label, 100.0 * mean(s.visibleError, s.visible),
              100.0 * ratio(s.visibleWithin10, s.visible), 100.0 * ratio(s.hiddenTracked, s.hidden),
              100.0 * ratio(s.visibleNotTracked, s.visible),
              100.0 * ratio(s.trackedWithin10, s.tracked));
  if (msPerFrame >= 0)
    std::printf(" %7.2f", msPerFrame);
  else
    std::printf("        ");
  if (two)
    std::printf(" %8.1f %8.1f %8.1f", 100.0 * mean(s.singleError, s.compared),
                100.0 * mean(s.fusedError, s.compared),
                100.0 * ratio(s.sideHiddenTracked, s.sideHidden));
  std::printf("\n");
}

void jsonStats(JsonWriter& j, const JointStats& s, bool two) {
  j.beginObject();
  j.key("visible_mean_error_m").value(mean(s.visibleError, s.visible));
  j.key("visible_within_10cm").value(ratio(s.visibleWithin10, s.visible));
  j.key("hidden_reported_tracked").value(ratio(s.hiddenTracked, s.hidden));
  j.key("visible_not_tracked").value(ratio(s.visibleNotTracked, s.visible));
  j.key("tracked_within_10cm").value(ratio(s.trackedWithin10, s.tracked));
  j.key("visible").value(s.visible);
  j.key("hidden").value(s.hidden);
  if (two) {
    j.key("single_mean_error_m").value(mean(s.singleError, s.compared));
    j.key("fused_mean_error_m").value(mean(s.fusedError, s.compared));
    j.key("side_hidden_reported_tracked").value(ratio(s.sideHiddenTracked, s.sideHidden));
    j.key("side_hidden").value(s.sideHidden);
  }
  j.endObject();
}

// "joints": {name: jsonStats}.
void jsonJoints(JsonWriter& j, const std::array<JointStats, kJointCount>& joints, bool two) {
  j.key("joints").beginObject();
  for (std::size_t k = 0; k < kJointCount; ++k) {
    j.key(jointName(k));
    jsonStats(j, joints[k], two);
  }
  j.endObject();
}

std::string percent(double r) {
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * r);
  return b;
}

void jsonReal(JsonWriter& j, const eval::JointFigures& f) {
  j.beginObject();
  j.key("frames").value(f.frames);
  j.key("within_10cm").value(f.ratio());
  j.key("median_error_m").value(static_cast<double>(f.medianErrorM));
  j.key("mean_offset_m").beginArray();
  for (int a = 0; a < 3; ++a) j.value(static_cast<double>(f.meanOffsetM[a]));
  j.endArray();
  j.key("offset_spread_m").beginArray();
  for (int a = 0; a < 3; ++a) j.value(static_cast<double>(f.offsetSpreadM[a]));
  j.endArray();
  j.endObject();
}

}  // namespace

void printVirtualTracking(const eval::VirtualTrackingReport& r,
                          const eval::VirtualTrackingOptions& o, bool json) {
  const bool two = o.twoSensors;
  if (json) {
    JsonWriter j;
    j.beginObject();
    j.key("sensors").value(two ? "front,left45" : "front");
    j.key("people").value(o.people);
    j.key("resolution").value(std::to_string(o.input.width) + "x" + std::to_string(o.input.height));
    j.key("background_removed").value(o.input.personOnly);
    j.key("frames").value(r.frames);
    j.key("ms_per_frame").value(1000.0 * mean(r.trackSeconds, r.frames));
    j.key("all");
    jsonStats(j, r.all, two);
    j.key("exercises").beginObject();
    for (const auto& st : r.exercises) {
      j.key(st.name).beginObject();
      j.key("frames").value(st.frames);
      j.key("ms_per_frame").value(1000.0 * mean(st.trackSeconds, st.frames));
      if (two) j.key("calibrations_refused").value(st.calibrationsRefused);
      j.key("all");
      jsonStats(j, st.all(), two);
      jsonJoints(j, st.joints, two);
      j.endObject();
    }
    j.endObject();
    jsonJoints(j, r.joints, two);
    j.endObject();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "body tracking on the virtual Kinect: %zu people, sensors %s, %dx%d depth%s, %zu "
        "frames\n",
        o.people, (two ? "front,left45" : "front"), o.input.width, o.input.height,
        o.input.personOnly ? " (background removed)" : "", r.frames);
    std::printf(
        "columns: visible-joint mean error (cm), visible within 10 cm (%%), hidden reported "
        "Tracked (%%),\n"
        "visible not Tracked (%%), Tracked within 10 cm (%%), ms per frame%s\n",
        two ? ", all-joint mean error after calibration (cm): front sensor alone, fused;\n"
                  "joints hidden from the side sensor that it reports Tracked (%)"
            : "");
    std::printf("%-16s %7s %8s %8s %8s %8s %7s%s\n", "", "err", "vis<10", "hid->T", "vis!T", "T<10",
                "ms", two ? "   single    fused  side:h->T" : "");
    for (const auto& st : r.exercises) {
      std::printf("== %s\n", st.name.c_str());
      for (std::size_t k = 0; k < kJointCount; ++k)
        printStats(std::string(jointName(k)).c_str(), st.joints[k], -1, two);
      printStats("(all joints)", st.all(), 1000.0 * mean(st.trackSeconds, st.frames), two);
      if (st.calibrationsRefused)
        std::printf(
            "   calibration refused for %zu of %zu people (%s): the true placement was used\n",
            st.calibrationsRefused, o.people, st.calibrationNote.c_str());
    }
    std::printf("== all exercises\n");
    for (std::size_t k = 0; k < kJointCount; ++k)
      printStats(std::string(jointName(k)).c_str(), r.joints[k], -1, two);
    printStats("(all joints)", r.all, 1000.0 * mean(r.trackSeconds, r.frames), two);
  }
}

void printRealTracking(const eval::RealTrackingReport& r, bool json) {
  if (json) {
    JsonWriter j;
    j.beginObject();
    j.key("sequences").value(r.sequences);
    j.key("frames").value(r.frames);
    j.key("ms_per_frame").value(r.msPerFrame);
    j.key("all");
    jsonReal(j, r.all);
    j.key("same_index_within_10cm").value(r.sameIndex.ratio());
    j.key("sequences_by_lag").beginArray();
    for (const std::size_t n : r.lagSequences) j.value(n);
    j.endArray();
    j.key("joints").beginObject();
    for (std::size_t k = 0; k < kJointCount; ++k) {
      j.key(jointName(k));
      jsonReal(j, r.joints[k]);
    }
    j.endObject();
    for (const auto* group : {&r.actions, &r.subjects}) {
      j.key(group == &r.actions ? "actions" : "subjects").beginObject();
      for (const auto& f : *group) j.key(f.name).value(f.ratio());
      j.endObject();
    }
    j.key("jitter_rms_m").beginObject();
    j.key("sequences").value(r.jitter.sequences);
    j.key("torso").value(r.jitter.torsoM);
    j.key("hands").value(r.jitter.handsM);
    j.key("sdk_torso").value(r.jitter.sdkTorsoM);
    j.key("sdk_hands").value(r.jitter.sdkHandsM);
    j.key("joints").beginObject();
    for (std::size_t k = 0; k < kJointCount; ++k) j.key(jointName(k)).value(r.jitter.jointM[k]);
    j.endObject();
    j.endObject();
    j.endObject();
    std::printf("%s\n", j.str().c_str());
    return;
  }
  std::printf(
      "body tracking on real depth against the Kinect SDK's skeleton: %zu sequences, %zu "
      "frames, %.2f ms per frame\n",
      r.sequences, r.frames, r.msPerFrame);
  std::printf(
      "columns: within 10 cm (%%), median error (cm), mean offset in the body frame (cm: left, "
      "up,\n"
      "forward) and its spread (cm, standard deviation per axis)\n");
  auto row = [](const char* name, const eval::JointFigures& f) {
    std::printf("%-16s %6s %6.1f   %6.1f %6.1f %6.1f   %5.1f %5.1f %5.1f\n", name,
                percent(f.ratio()).c_str(), 100.0 * f.medianErrorM, 100.0 * f.meanOffsetM.x(),
                100.0 * f.meanOffsetM.y(), 100.0 * f.meanOffsetM.z(), 100.0 * f.offsetSpreadM.x(),
                100.0 * f.offsetSpreadM.y(), 100.0 * f.offsetSpreadM.z());
  };
  for (std::size_t k = 0; k < kJointCount; ++k) row(std::string(jointName(k)).c_str(), r.joints[k]);
  row("(all joints)", r.all);
  std::printf(
      "the SDK's stream lags the depth by 0 / 1 / 2 frames in %zu / %zu / %zu sequences (taken as "
      "it lags); depth frame k against the SDK's row k: %s %% of all joints within 10 cm\n",
      r.lagSequences[0], r.lagSequences[1], r.lagSequences[2],
      percent(r.sameIndex.ratio()).c_str());
  std::printf("== all joints within 10 cm, per action\n");
  for (const auto& f : r.actions)
    std::printf("%-20s %6s\n", f.name.c_str(), percent(f.ratio()).c_str());
  std::printf("== per subject\n");
  for (const auto& f : r.subjects)
    std::printf("%-20s %6s\n", f.name.c_str(), percent(f.ratio()).c_str());
  std::printf(
      "== jitter: frame-to-frame noise over the first second of %zu sequences, RMS (cm): ours, "
      "the SDK's\n",
      r.jitter.sequences);
  std::printf("torso %.2f %.2f, hands and wrists %.2f %.2f\n", 100.0 * r.jitter.torsoM,
              100.0 * r.jitter.sdkTorsoM, 100.0 * r.jitter.handsM, 100.0 * r.jitter.sdkHandsM);
}

}  // namespace tandem::cli
