#pragma once
// The stored calibration (SPEC §5 "Calibration is stored and survives a restart"): the solved
// Calibration with the identity of each sensor it was made for, as readable text with a SHA-256.
// It is reused only while every sensor is the same one, on the same USB port, not moved.
//
//   tandem-calibration 1
//   created: 1765771234                       seconds since 1970 (shown to a technician)
//   sensors: 2
//   sensor: 0 serial=A00366A08819045A port=1-1.2 gravity=0.0123,-9.79,0.41   (or gravity=none)
//   transform: 0 r=r00,r01,...,r22 t=x,y,z residual-mm=12.5 pairs=340        (one per sensor)
//   limbs: 0 0.121 0.25 ...                   the 20 limb lengths (m), [0] is 0
//   body-frame: r=r00,...,r22 origin=x,y,z
//   sha256: <64 hex digits>                   over every line above
//
// Decoding checks everything: the order of the lines, counts, finite numbers, rotations that are
// rotations (orthonormal within 1e-3, determinant +1), translations within 10 m, limb lengths
// within [0, kMaxStoredLimbM], printable identities, and the checksum.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/sha256.hpp"
#include "core/calibration.hpp"
#include "core/result.hpp"

namespace tandem {

struct SensorIdentity {
  std::string serial;           // the sensor's serial number
  std::string port;             // where it is plugged in (USB bus path), or a placement name
  std::optional<Vec3> gravity;  // averaged accelerometer reading in the camera frame (m/s^2)

  bool operator==(const SensorIdentity&) const = default;
};

struct StoredCalibration {
  std::int64_t createdUnixSeconds = 0;
  std::vector<SensorIdentity> sensors;  // one per sensor of calibration, main sensor first
  Calibration calibration;
};

// The tilt beyond which a sensor counts as moved. At 2.5 m (the middle of the Kinect's range) a
// tilt of 1.5 degrees shifts a joint by about 6.5 cm, over the 4 cm RMS residual at which a
// calibration is refused (RigidFitOptions::maxResidualRmsM); the accelerometer, averaged over
// a second, is steady to a few tenths of a degree, so standing still never trips it.
inline constexpr float kDefaultMaxTiltDeg = 1.5f;
inline constexpr float kMaxStoredLimbM = 0.80f;

// sha256: the checksum's hash (core computes none; the box passes io::sha256Hex).
std::string encodeCalibration(const StoredCalibration& c, Sha256Hex sha256);
Result<StoredCalibration> decodeCalibration(std::string_view text, Sha256Hex sha256);

// Refused, with the reason, when the sensors now attached are not those of the calibration:
// another count, a serial changed (another sensor in its place), a sensor on another port
// (replugged elsewhere: the order of sensors may have changed), or gravity turned by more than
// maxTiltDeg (moved). A sensor without an accelerometer reading now or then is not checked for
// tilt.
Result<void> stillValid(const StoredCalibration& stored, std::span<const SensorIdentity> now,
                        float maxTiltDeg = kDefaultMaxTiltDeg);

}  // namespace tandem
