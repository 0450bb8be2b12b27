// The strict-tier helper (tests/support/tier_skip.hpp): which labels TANDEM_REQUIRE_TIERS names,
// and that a required tier that cannot run fails with its reason instead of skipping.

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "tier_skip.hpp"

namespace {

void cannotRunDisplay() {
  TANDEM_SKIP_OR_FAIL("display", "no off-screen EGL: " << 42);
}

class TierSkip : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = std::getenv("TANDEM_REQUIRE_TIERS")) saved_ = v, hadValue_ = true;
  }
  void TearDown() override {
    if (hadValue_)
      setenv("TANDEM_REQUIRE_TIERS", saved_.c_str(), 1);
    else
      unsetenv("TANDEM_REQUIRE_TIERS");
  }
  std::string saved_;
  bool hadValue_ = false;
};

TEST_F(TierSkip, NamesOnlyTheListedLabels) {
  unsetenv("TANDEM_REQUIRE_TIERS");
  EXPECT_FALSE(tandem::test::tierRequired("display"));
  setenv("TANDEM_REQUIRE_TIERS", "usb, display", 1);
  EXPECT_TRUE(tandem::test::tierRequired("display"));
  EXPECT_TRUE(tandem::test::tierRequired("usb"));
  EXPECT_FALSE(tandem::test::tierRequired("unit"));
  setenv("TANDEM_REQUIRE_TIERS", "displays,usb2", 1);  // whole labels only
  EXPECT_FALSE(tandem::test::tierRequired("display"));
  EXPECT_FALSE(tandem::test::tierRequired("usb"));
  setenv("TANDEM_REQUIRE_TIERS", "", 1);
  EXPECT_FALSE(tandem::test::tierRequired("display"));
}

TEST_F(TierSkip, ARequiredTierThatCannotRunFailsWithItsReason) {
  setenv("TANDEM_REQUIRE_TIERS", "display", 1);
  EXPECT_FATAL_FAILURE(cannotRunDisplay(), "cannot run: no off-screen EGL: 42");
}

}  // namespace
