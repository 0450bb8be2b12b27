#pragma once
// The calibration kept under <state>/calibration/current.calibration (SPEC §5, §12): written
// atomically (temporary file, fsync, rename, fsync of the folder), so a power cut leaves the old
// calibration or the new one; reused after a restart while the same sensors sit on the same
// ports, unmoved (core/calibration_file.hpp's stillValid).
// \context Off the frame loop: at start, and when a calibration succeeds.

#include <string>

#include "core/calibration_file.hpp"

namespace tandem::calibration {

class CalibrationStore {
 public:
  explicit CalibrationStore(const std::string& stateDir);

  const std::string& path() const { return path_; }

  // NotFound when none was stored; BadInput (with the reason) when the file is damaged.
  Result<StoredCalibration> load() const;
  Result<void> save(const StoredCalibration& c) const;

  // The stored calibration when it is still valid for the sensors attached now; otherwise the
  // reason it cannot be reused (none stored, damaged, another sensor, replugged, moved).
  Result<Calibration> reuse(std::span<const SensorIdentity> attached,
                            float maxTiltDeg = kDefaultMaxTiltDeg) const;

 private:
  std::string folder_;
  std::string path_;
};

}  // namespace tandem::calibration
