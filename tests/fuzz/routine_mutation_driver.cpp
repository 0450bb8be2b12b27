// Runs the routine file's fuzz entry point on deterministic mutations of valid routine files, in
// the manner of mutation.hpp. Half of the mutants get their sha256 line recomputed, so that
// the checks behind the checksum (limits, numbers, steps, frames) see hostile input too.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/body_frame.hpp"
#include "core/routine_file.hpp"
#include "io/sha256.hpp"
#include "mutation.hpp"
#include "synthetic_person.hpp"

namespace tandem {
namespace {

std::string seed(const test::Motion& motion, std::size_t frames, bool steps,
                 std::size_t moreTakes = 0) {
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
  r.moreTakes.assign(moreTakes, r.frames);  // format 2
  const auto b = encodeRoutine(r, io::sha256Hex);
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

std::string resealed(std::string file) {
  const std::size_t shaAt = file.find("sha256: ");
  const std::size_t endAt = shaAt == std::string::npos ? shaAt : file.find("\nend\n", shaAt);
  if (endAt == std::string::npos || endAt < shaAt + 72) return file;
  file.replace(shaAt + 8, 64,
               io::sha256Hex(std::string(file.substr(0, shaAt)) + file.substr(endAt + 5)));
  return file;
}

using namespace std::string_view_literals;

constexpr std::string_view kTokens[] = {"nan"sv,
                                        "inf"sv,
                                        "-1e39"sv,
                                        "1e308"sv,
                                        "\n"sv,
                                        "\\"sv,
                                        "\\n"sv,
                                        ": "sv,
                                        "step: 0 5 x\n"sv,
                                        "frames: 18001"sv,
                                        "more-takes: 30 30 30 30 30"sv,
                                        "99999999999999999999"sv,
                                        "-"sv,
                                        "\xff\xff\xff\x7f"sv,
                                        "\x00\x00\xc0\x7f"sv,
                                        "end\n"sv,
                                        " "sv};

// Up to 6 edits, no splices from the other seed: the mutants stay close enough to valid that
// after resealing they reach the checks behind the checksum.
std::string mutate(std::string s, std::mt19937& rng) {
  s = test::mutate(std::move(s), rng, test::MutationRules{kTokens, 6, {}});
  return rng() % 2 ? resealed(s) : s;
}

TEST(FuzzRoutineFile, SurvivesDeterministicMutationsOfValidFiles) {
  std::mt19937 rng(20261215);
  const std::vector<std::string> inputs = {seed(test::armRaise, 30, true),
                                           seed(test::marching, 45, false),
                                           seed(test::armRaise, 30, false, 2)};
  for (const std::string& s : inputs) {
    ASSERT_TRUE(decodeRoutine(std::as_bytes(std::span(s.data(), s.size())), io::sha256Hex));
    test::feed(s);
  }
  for (int k = 0; k < 3000; ++k) {
    test::feed(mutate(inputs[static_cast<std::size_t>(k) % inputs.size()], rng));
  }
  SUCCEED() << "3000 mutations decoded or refused without a crash";
}

}  // namespace
}  // namespace tandem
