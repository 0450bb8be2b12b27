// Runs the skeleton text decoders' fuzz entry point on deterministic mutations (mutation.hpp) of
// valid files of each format it reads. A crash or trap fails the test.

#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "core/skeleton_text.hpp"
#include "mutation.hpp"
#include "synthetic_person.hpp"

namespace tandem {
namespace {

std::vector<std::string> seeds() {
  std::string v1, v2 = "Version0.1\n";
  for (int f = 0; f < 4; ++f) {
    v1 += std::to_string(10 + 2 * f);
    for (int k = 0; k < 60; ++k) v1 += " " + std::to_string(0.1 * k - 2);
    v1 += "\n";
    v2 += std::to_string(100 + f) + ",5," + std::to_string(1000 + 33 * f);
    for (const char* n :
         {"SpineBase",     "SpineMid",    "Neck",      "Head",          "ShoulderLeft",
          "ElbowLeft",     "WristLeft",   "HandLeft",  "ShoulderRight", "ElbowRight",
          "WristRight",    "HandRight",   "HipLeft",   "KneeLeft",      "AnkleLeft",
          "FootLeft",      "HipRight",    "KneeRight", "AnkleRight",    "FootRight",
          "SpineShoulder", "HandTipLeft", "ThumbLeft", "HandTipRight",  "ThumbRight"}) {
      v2 += ",(" + std::string(n) + ",Tracked,0.1,-0.2,2.3,100.1,200.2)";
    }
    v2 += "\n";
  }
  return {encodeTandemCsv(test::perform(test::armRaise, 4)), v1, v2};
}

using namespace std::string_view_literals;

constexpr std::string_view kTokens[] = {"nan"sv,
                                        "inf"sv,
                                        "-1e39"sv,
                                        "1e308"sv,
                                        "("sv,
                                        ")"sv,
                                        ","sv,
                                        "\n"sv,
                                        "\r\n"sv,
                                        "\0"sv,
                                        "Tracked"sv,
                                        "# tandem-skeleton-csv 1\n"sv,
                                        "Version0.1\n"sv,
                                        "99999999999999999999"sv,
                                        "-"sv,
                                        "T"sv,
                                        "N"sv,
                                        "  "sv};

TEST(FuzzSkeletonText, SurvivesDeterministicMutationsOfValidFiles) {
  std::mt19937 rng(20261213);
  const auto inputs = seeds();
  for (const std::string& seed : inputs) test::feed(seed);
  const test::MutationRules rules{kTokens, 8, inputs};
  for (int k = 0; k < 3000; ++k) {
    test::feed(test::mutate(inputs[static_cast<std::size_t>(k) % inputs.size()], rng, rules));
  }
  SUCCEED() << "3000 mutations decoded or refused without a crash";
}

}  // namespace
}  // namespace tandem
