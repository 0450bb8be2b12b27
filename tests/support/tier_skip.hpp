#pragma once
// Honest skips, and a strict mode where a skip would hide a bug (STYLE.md §12). A test whose
// tier cannot run here (no off-screen EGL for `display`, no umockdev for `usb`, ...) calls
//
//   TANDEM_SKIP_OR_FAIL("display", "no off-screen EGL here: " << error.message);
//
// It skips with that reason, unless the environment variable TANDEM_REQUIRE_TIERS (labels
// separated by commas, e.g. "display,usb") names the tier: then it fails with the reason, so
// that where CI promises the tier runs, a broken environment reads as a failure, not a skip.
// The reason may be a `<<` chain. Use it from a test body or a fixture's SetUp().

#include <gtest/gtest.h>

#include <cstdlib>
#include <string_view>

namespace tandem::test {

// Whether TANDEM_REQUIRE_TIERS names `tier` (exactly, between commas; spaces around ignored).
inline bool tierRequired(std::string_view tier) {
  const char* env = std::getenv("TANDEM_REQUIRE_TIERS");
  if (env == nullptr) return false;
  std::string_view list(env);
  while (!list.empty()) {
    const auto comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (!item.empty() && item == tier) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

}  // namespace tandem::test

#define TANDEM_SKIP_OR_FAIL(tier, why)                                                         \
  do {                                                                                         \
    if (::tandem::test::tierRequired(tier)) {                                                  \
      GTEST_FAIL() << "the " << (tier) << " tier is required here (TANDEM_REQUIRE_TIERS) but " \
                   << "cannot run: " << why;                                                   \
    } else {                                                                                   \
      GTEST_SKIP() << why;                                                                     \
    }                                                                                          \
  } while (false)
