// tandem eval tracking: the depth can reach the tracker as other recordings bring it (another
// resolution, the background removed), and the report says which; a bad size is refused.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "eval/tracking_real.hpp"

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

// The SDK's rows come into our skeleton space: x negated, the dataset's left joints are our right
// ones (data/README.md); a row with a missing coordinate is refused with its line.
TEST(EvalTrackingCommand, RealReferenceRowsAreMirroredAndTheirSidesExchanged) {
  const auto path = std::filesystem::temp_directory_path() / "tandem_utd_reference.txt";
  {
    std::ofstream f(path);
    f << "0";
    for (int j = 0; j < 20; ++j) f << " " << 0.01 * j << " " << 0.1 + j << " " << 2.5;
    f << "\n";
  }
  auto rows = eval::readUtdMhadReference(path.string());
  ASSERT_TRUE(rows) << rows.error().message;
  ASSERT_EQ(rows->size(), 1u);
  const Skeleton& s = rows->front();
  // The dataset's ShoulderLeft (its 5th joint, x 0.04) is our ShoulderRight, x negated.
  EXPECT_FLOAT_EQ(s.position[index(Joint::ShoulderRight)].x(), -0.04f);
  EXPECT_FLOAT_EQ(s.position[index(Joint::ShoulderRight)].y(), 4.1f);
  EXPECT_FLOAT_EQ(s.position[index(Joint::ShoulderLeft)].x(), -0.08f);
  EXPECT_FLOAT_EQ(s.position[index(Joint::FootLeft)].y(), 19.1f);
  EXPECT_FLOAT_EQ(s.position[index(Joint::Head)].x(), -0.03f);
  {
    std::ofstream f(path, std::ios::app);
    f << "1 0.1 0.2\n";
  }
  auto bad = eval::readUtdMhadReference(path.string());
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find(":2:"), std::string::npos) << bad.error().message;
  std::filesystem::remove(path);
}

TEST(EvalTrackingCommand, RealOptionsAreChecked) {
  EXPECT_EQ(run({"--subjects", "1"}), cli::kExitBadInput);  // without --real
  EXPECT_EQ(run({"--real", "/nonexistent/utd-mhad"}), cli::kExitBadInput);
  EXPECT_EQ(run({"--real", "/tmp", "--subjects", "1.5"}), cli::kExitBadInput);
}

}  // namespace
}  // namespace tandem
