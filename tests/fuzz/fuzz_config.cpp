// Fuzz target: the configuration decoder (SPEC §12): any text gives a configuration or errors
// naming file, line and key; never a crash.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto c = tandem::config::parseConfig(text, "fuzz.toml");
  if (!c) {
    if (!c.error().message.starts_with("fuzz.toml")) __builtin_trap();  // says where
  }
  return 0;
}
