#pragma once
// Deterministic mutations of valid inputs for the fuzz targets' CTest drivers, so that every
// build, not only a clang one, feeds the decoders hostile input: bit flips, byte changes,
// insertions of hostile tokens, deletions, truncations, splices from the input itself or from
// another seed. A crash or trap in the entry point fails the test.

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace tandem::test {

struct MutationRules {
  std::span<const std::string_view> tokens;  // inserted whole; may hold NUL bytes
  int maxEdits = 8;                          // 1..maxEdits edits per mutant
  std::span<const std::string> donors;       // other seeds to splice from (may be empty)
};

inline std::string mutate(std::string s, std::mt19937& rng, const MutationRules& rules) {
  const int edits = 1 + static_cast<int>(rng() % static_cast<unsigned>(rules.maxEdits));
  const unsigned kinds = rules.donors.empty() ? 6 : 7;
  for (int e = 0; e < edits; ++e) {
    if (s.empty()) s = "x";
    const std::size_t at = rng() % s.size();
    switch (rng() % kinds) {
      case 0:
        s[at] = static_cast<char>(s[at] ^ (1 << (rng() % 8)));
        break;
      case 1:
        s[at] = static_cast<char>(rng() % 256);
        break;
      case 2:
        s.insert(at, rules.tokens[rng() % rules.tokens.size()]);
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
      default: {
        const std::string& o = rules.donors[rng() % rules.donors.size()];
        if (!o.empty()) s.insert(at, o.substr(rng() % o.size(), 1 + rng() % 64));
        break;
      }
    }
  }
  return s;
}

inline void feed(const std::string& input) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
}

}  // namespace tandem::test
