#include "calibration/calibration_store.hpp"

#include "io/binary_file.hpp"
#include "io/sha256.hpp"
#include "io/text_file.hpp"

namespace tandem::calibration {

CalibrationStore::CalibrationStore(const std::string& stateDir)
    : folder_(stateDir + "/calibration"), path_(folder_ + "/current.calibration") {}

Result<StoredCalibration> CalibrationStore::load() const {
  auto text = io::readTextFile(path_, 64 * 1024);
  if (!text) return std::unexpected(text.error());
  auto c = decodeCalibration(*text, io::sha256Hex);
  if (!c) return fail(c.error().code, path_ + ": " + c.error().message);
  return c;
}

Result<void> CalibrationStore::save(const StoredCalibration& c) const {
  if (auto ok = io::makeFolders(folder_); !ok) return ok;
  const std::string text = encodeCalibration(c, io::sha256Hex);
  return io::writeFileAtomically(path_, std::as_bytes(std::span(text.data(), text.size())));
}

Result<Calibration> CalibrationStore::reuse(std::span<const SensorIdentity> attached,
                                            float maxTiltDeg) const {
  auto stored = load();
  if (!stored) return std::unexpected(stored.error());
  if (auto ok = stillValid(*stored, attached, maxTiltDeg); !ok) return std::unexpected(ok.error());
  return stored->calibration;
}

}  // namespace tandem::calibration
