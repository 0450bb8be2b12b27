// Fuzz target: the stored calibration's decoder (SPEC §5, §12), with its own deterministic
// mutation test (mutation.hpp; half the mutants resealed, so the checks
// behind the checksum see hostile values too). Whatever decodes re-encodes to text that decodes
// to the same encoding (numbers may have been written non-canonically, e.g. "1.50").

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <string_view>

#include "core/calibration_file.hpp"
#include "io/sha256.hpp"
#include "mutation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto c = tandem::decodeCalibration(text, tandem::io::sha256Hex);
  if (c) {
    const std::string again = tandem::encodeCalibration(*c, tandem::io::sha256Hex);
    auto back = tandem::decodeCalibration(again, tandem::io::sha256Hex);
    if (!back || tandem::encodeCalibration(*back, tandem::io::sha256Hex) != again) __builtin_trap();
  } else if (c.error().message.empty()) {
    __builtin_trap();
  }
  return 0;
}

namespace tandem {
namespace {

std::string seed() {
  StoredCalibration c;
  c.createdUnixSeconds = 1765771234;
  c.sensors = {{"A00366A08819045A", "1-1.2", Vec3(0.1f, -9.8f, 0.3f)}, {"B1", "2-1", std::nullopt}};
  c.calibration.sensorCount = 2;
  c.calibration.sensorToMain[1].translation = Vec3(1.5f, 0, 0.9f);
  c.calibration.residualMm[1] = 12;
  c.calibration.pairs[1] = 300;
  for (std::size_t j = 1; j < kJointCount; ++j) c.calibration.limbLengths[j] = 0.2f;
  return encodeCalibration(c, tandem::io::sha256Hex);
}

std::string resealed(std::string t) {
  const std::size_t at = t.rfind("sha256: ");
  if (at == std::string::npos || at + 72 > t.size()) return t;
  t.replace(at + 8, 64, io::sha256Hex(std::string_view(t).substr(0, at)));
  return t;
}

TEST(FuzzCalibrationFile, SurvivesDeterministicMutationsOfAValidFile) {
  std::mt19937 rng(20261216);
  const std::string s = seed();
  ASSERT_TRUE(decodeCalibration(s, tandem::io::sha256Hex));
  constexpr std::string_view kTokens[] = {"nan",
                                          "inf",
                                          "-1e39",
                                          "1e308",
                                          ",",
                                          "=",
                                          " ",
                                          "\n",
                                          "none",
                                          "-",
                                          "sensor: 0 serial=x port=y gravity=none\n",
                                          "99999999999"};
  const test::MutationRules rules{kTokens, 6, {}};
  for (int k = 0; k < 3000; ++k) {
    const std::string m = test::mutate(s, rng, rules);
    test::feed(rng() % 2 ? resealed(m) : m);
  }
  SUCCEED();
}

}  // namespace
}  // namespace tandem
