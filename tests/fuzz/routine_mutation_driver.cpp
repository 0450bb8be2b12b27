// Runs the routine file's fuzz entry point on deterministic mutations of valid routine files, in
// the manner of mutation_driver.cpp. Half of the mutants get their sha256 line recomputed, so that
// the checks behind the checksum (limits, numbers, steps, frames) see hostile input too.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/body_frame.hpp"
#include "core/routine_file.hpp"
#include "core/sha256.hpp"
#include "synthetic_person.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace tandem {
namespace {

std::string seed(const test::Motion& motion, std::size_t frames, bool steps) {
  Routine r;
  r.id = "seed";
  r.name = "Seed";
  r.description = "A seed\nfor mutations";
  r.recorded = "2026-12-15";
  const auto sensor = test::perform(motion, frames);
  const auto body = bodyFrameOfRecording(sensor);
  r.frames.resize(sensor.size());
  for (std::size_t k = 0; k < sensor.size(); ++k) toBodyFrame(sensor[k], *body, r.frames[k]);
  if (steps) r.steps = {{0, 9, "first"}, {12, 29, "second"}};
  const auto b = encodeRoutine(r);
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

std::string resealed(std::string file) {
  const std::size_t shaAt = file.find("sha256: ");
  const std::size_t endAt = shaAt == std::string::npos ? shaAt : file.find("\nend\n", shaAt);
  if (endAt == std::string::npos || endAt < shaAt + 72) return file;
  Sha256 h;
  h.update(std::string_view(file).substr(0, shaAt));
  h.update(std::string_view(file).substr(endAt + 5));
  file.replace(shaAt + 8, 64, toHex(h.finish()));
  return file;
}

std::string mutate(std::string s, std::mt19937& rng) {
  static const char* tokens[] = {"nan",
                                 "inf",
                                 "-1e39",
                                 "1e308",
                                 "\n",
                                 "\\",
                                 "\\n",
                                 ": ",
                                 "step: 0 5 x\n",
                                 "frames: 18001",
                                 "99999999999999999999",
                                 "-",
                                 "\xff\xff\xff\x7f",
                                 "\x00\x00\xc0\x7f",
                                 "end\n",
                                 " "};
  const int edits = 1 + static_cast<int>(rng() % 6);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = rng() % s.size();
    switch (rng() % 6) {
      case 0:
        s[at] = static_cast<char>(s[at] ^ (1 << (rng() % 8)));
        break;
      case 1:
        s[at] = static_cast<char>(rng() % 256);
        break;
      case 2:
        s.insert(at, tokens[rng() % std::size(tokens)]);
        break;
      case 3:
        s.erase(at, 1 + rng() % 16);
        break;
      case 4:
        s.resize(at);
        break;
      case 5:
        s.insert(at, s.substr(rng() % s.size(), 1 + rng() % 64));
        break;
    }
  }
  return rng() % 2 ? resealed(s) : s;
}

TEST(FuzzRoutineFile, SurvivesDeterministicMutationsOfValidFiles) {
  std::mt19937 rng(20261215);
  const std::vector<std::string> inputs = {seed(test::armRaise, 30, true),
                                           seed(test::marching, 45, false)};
  for (const std::string& s : inputs) {
    ASSERT_TRUE(decodeRoutine(std::as_bytes(std::span(s.data(), s.size()))));
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  }
  for (int k = 0; k < 3000; ++k) {
    const std::string m = mutate(inputs[static_cast<std::size_t>(k) % inputs.size()], rng);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(m.data()), m.size());
  }
  SUCCEED() << "3000 mutations decoded or refused without a crash";
}

}  // namespace
}  // namespace tandem
