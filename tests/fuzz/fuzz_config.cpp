// Fuzz target: the configuration parser (SPEC §12), with its own deterministic mutation test of
// a full configuration. Every refusal names where (file:line).

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>

#include "config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto c = tandem::config::parseConfig(text, "fuzz.toml");
  if (!c && !c.error().message.starts_with("fuzz.toml:")) __builtin_trap();
  return 0;
}

namespace tandem {
namespace {

constexpr const char* kSeed = R"([[sensors]]
kind = "virtual"
placement = "front"
[[sensors]]
kind = "replay"
path = "/media/rec"
[screen]
kind = "offscreen"
width = 1280
height = 720
[inputs]
stdin = true
[inputs.gpio]
chip = "gpiochip0"
start = 17
long_press_ms = 1500
[inputs.evdev]
device = "/dev/input/event0"
start_key = "KEY_ENTER"
[grading]
palette = "colour-blind"
[realtime]
sched_fifo_priority = 10
[import]
trusted_keys = ["/etc/tandem/a.pub"]
[paths]
state_dir = "/var/lib/tandem"
)";

TEST(FuzzConfig, SurvivesDeterministicMutationsOfAFullConfiguration) {
  std::mt19937 rng(20261217);
  const std::string s = kSeed;
  ASSERT_TRUE(config::parseConfig(s, "fuzz.toml"));
  static const char* tokens[] = {"[",
                                 "]",
                                 "[[",
                                 "]]",
                                 "=",
                                 "\"",
                                 "'''",
                                 "\"\"\"",
                                 "\n",
                                 "#",
                                 "nan",
                                 "inf",
                                 "-9223372036854775809",
                                 "1e999",
                                 "{",
                                 "}",
                                 ",",
                                 "\\u0000",
                                 "\xff",
                                 "true",
                                 "1979-05-27T07:32:00Z",
                                 "."};
  for (int k = 0; k < 3000; ++k) {
    std::string m = s;
    const int edits = 1 + static_cast<int>(rng() % 6);
    for (int e = 0; e < edits && !m.empty(); ++e) {
      const std::size_t at = rng() % m.size();
      switch (rng() % 5) {
        case 0:
          m[at] = static_cast<char>(m[at] ^ (1 << (rng() % 8)));
          break;
        case 1:
          m.insert(at, tokens[rng() % std::size(tokens)]);
          break;
        case 2:
          m.erase(at, 1 + rng() % 12);
          break;
        case 3:
          m.resize(at);
          break;
        case 4:
          m.insert(at, m.substr(rng() % m.size(), 1 + rng() % 40));
          break;
      }
    }
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(m.data()), m.size());
  }
  SUCCEED();
}

}  // namespace
}  // namespace tandem
