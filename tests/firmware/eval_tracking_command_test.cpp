// tandem eval tracking: the depth can reach the tracker as other recordings bring it (another
// resolution, the background removed), and the report says which; a bad size is refused.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli/command.hpp"

namespace tandem::cli {
int runEvalTracking(std::span<const std::string_view> args);
}  // namespace tandem::cli

namespace tandem {
namespace {

int run(std::initializer_list<std::string_view> args) {
  std::vector<std::string_view> v(args);
  return cli::runEvalTracking(v);
}

// The number after "key": in the JSON text, from the first occurrence on.
double number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return -1;
  return std::stod(json.substr(at + key.size() + 3));
}

TEST(EvalTrackingCommand, TracksHalfResolutionDepthWithTheBackgroundRemoved) {
  testing::internal::CaptureStdout();
  const int exit = run({"--exercises", "bar-curl", "--people", "1", "--seconds", "3",
                        "--resolution", "320x240", "--background-removed", "--json"});
  const std::string out = testing::internal::GetCapturedStdout();
  ASSERT_EQ(exit, cli::kExitOk) << out;
  EXPECT_NE(out.find("\"resolution\":\"320x240\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"background_removed\":true"), std::string::npos) << out;
  // The person is followed without the room: the first "all" holds every joint of the run. A
  // lost fit (the joints left where the person was first seen) is tens of centimetres off; the
  // slim person's bar-curl tracks within a few at full resolution with the room.
  EXPECT_GT(number(out, "visible"), 0.0);
  EXPECT_LT(number(out, "visible_mean_error_m"), 0.12) << out;
}

TEST(EvalTrackingCommand, RefusesAResolutionOutsideItsRange) {
  EXPECT_EQ(run({"--resolution", "100x80"}), cli::kExitBadInput);
  EXPECT_EQ(run({"--resolution", "640"}), cli::kExitBadInput);
  EXPECT_EQ(run({"--resolution", "640x480.5"}), cli::kExitBadInput);
}

}  // namespace
}  // namespace tandem
