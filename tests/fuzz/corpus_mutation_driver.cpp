// Runs a fuzz target's entry point on deterministic mutations (mutation.hpp) of its committed
// corpus (tests/fuzz/corpus/<target>/, the same seeds libFuzzer starts from). A crash or trap
// fails the test.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "mutation.hpp"

namespace {

std::vector<std::string> corpus() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(TANDEM_FUZZ_CORPUS)) {
    std::ifstream f(e.path(), std::ios::binary);
    out.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  return out;
}

using namespace std::string_view_literals;

constexpr std::string_view kTokens[] = {"\n"sv,
                                        " "sv,
                                        "0"sv,
                                        "-1"sv,
                                        "99999999999999999999"sv,
                                        "nan"sv,
                                        "../"sv,
                                        "/"sv,
                                        "."sv,
                                        "end\n"sv,
                                        "key: "sv,
                                        "routine: "sv,
                                        "\xff\xff\xff\x7f"sv,
                                        "\0\0\0\0\0\0\xf0\x7f"sv};

TEST(FuzzCorpus, SurvivesDeterministicMutationsOfTheCorpus) {
  const auto seeds = corpus();
  ASSERT_FALSE(seeds.empty()) << "no seeds in " << TANDEM_FUZZ_CORPUS;
  std::mt19937 rng(20261215);
  for (const std::string& s : seeds) tandem::test::feed(s);
  const tandem::test::MutationRules rules{kTokens, 8, seeds};
  for (int k = 0; k < 5000; ++k) {
    tandem::test::feed(
        tandem::test::mutate(seeds[static_cast<std::size_t>(k) % seeds.size()], rng, rules));
  }
  SUCCEED() << seeds.size() << " seeds and 5000 mutations decoded or refused without a crash";
}

}  // namespace
