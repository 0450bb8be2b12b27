// Runs a fuzz target's entry point on deterministic mutations of its committed corpus
// (tests/fuzz/corpus/<target>/, the same seeds libFuzzer starts from), so that every build, not
// only a clang one, exercises the decoder on hostile input. A crash or trap fails the test.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::string> corpus() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(TANDEM_FUZZ_CORPUS)) {
    std::ifstream f(e.path(), std::ios::binary);
    out.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  return out;
}

std::string mutate(std::string s, std::mt19937& rng, const std::vector<std::string>& all) {
  static const char* tokens[] = {"\n",
                                 " ",
                                 "0",
                                 "-1",
                                 "99999999999999999999",
                                 "nan",
                                 "../",
                                 "/",
                                 ".",
                                 "end\n",
                                 "key: ",
                                 "routine: ",
                                 "\xff\xff\xff\x7f",
                                 "\0\0\0\0\0\0\xf0\x7f"};
  const int edits = 1 + static_cast<int>(rng() % 8);
  for (int e = 0; e < edits; ++e) {
    if (s.empty()) s = "x";
    const std::size_t at = rng() % s.size();
    switch (rng() % 7) {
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
      case 6: {
        const std::string& o = all[rng() % all.size()];
        if (!o.empty()) s.insert(at, o.substr(rng() % o.size(), 1 + rng() % 64));
        break;
      }
    }
  }
  return s;
}

TEST(FuzzCorpus, SurvivesDeterministicMutationsOfTheCorpus) {
  const auto seeds = corpus();
  ASSERT_FALSE(seeds.empty()) << "no seeds in " << TANDEM_FUZZ_CORPUS;
  std::mt19937 rng(20261215);
  for (const std::string& s : seeds) {
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  }
  for (int k = 0; k < 5000; ++k) {
    const std::string m = mutate(seeds[static_cast<std::size_t>(k) % seeds.size()], rng, seeds);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(m.data()), m.size());
  }
  SUCCEED() << seeds.size() << " seeds and 5000 mutations decoded or refused without a crash";
}

}  // namespace
