// tandem simulate (issue 3): what it writes, and that `tandem score` reads its skeletons.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/command.hpp"
#include "core/skeleton_text.hpp"
#include "test_files.hpp"

namespace tandem::cli {
int runSimulate(std::span<const std::string_view> args);
int runScore(std::span<const std::string_view> args);
}  // namespace tandem::cli

namespace tandem {
namespace {

namespace fs = std::filesystem;

int simulate(std::initializer_list<std::string_view> args) {
  std::vector<std::string_view> v(args);
  return cli::runSimulate(v);
}

TEST(SimulateCommand, WritesDepthColourTruthAndSkeletonsPerSensor) {
  const fs::path dir = fs::temp_directory_path() / ("tandem-simulate-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(simulate({"--exercise", "bar-curl", "--mistake", "--sensors", "front,1.5,1.0,2.7,30,0",
                      "--seconds", "0.2", "--seed", "4", "--stature", "1.6", "--raw", "--out", dir.string()}),
            cli::kExitOk);
  for (const char* sensor : {"front", "custom1"}) {
    for (int k = 0; k < 6; ++k) {
      char name[16];
      std::snprintf(name, sizeof name, "%06d.png", k);
      EXPECT_TRUE(fs::exists(dir / sensor / "depth" / name)) << sensor << " " << name;
      EXPECT_TRUE(fs::exists(dir / sensor / "color" / name)) << sensor << " " << name;
      EXPECT_TRUE(fs::exists(dir / sensor / "raw" / name)) << sensor << " " << name;
    }
    EXPECT_FALSE(fs::exists(dir / sensor / "depth" / "000006.png"));
    const std::string png = test::readFile(dir / sensor / "depth" / "000000.png");
    ASSERT_GT(png.size(), 33u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    EXPECT_EQ(static_cast<int>(png[24]), 16);  // IHDR bit depth: 16-bit millimetres
    auto sk = decodeSkeletonText(test::readFile(dir / sensor / "skeleton.csv"), SkeletonFormat::TandemCsv);
    ASSERT_TRUE(sk) << sk.error().message;
    EXPECT_EQ(sk->size(), 6u);
    EXPECT_TRUE(sk->front().anyTracked());
    const std::string truth = test::readFile(dir / sensor / "truth.csv");
    EXPECT_NE(truth.find("HipCenter.visible"), std::string::npos);
    EXPECT_EQ(std::count(truth.begin(), truth.end(), '\n'), 3 + 6);
  }
  const std::string room = test::readFile(dir / "truth.csv");
  EXPECT_EQ(std::count(room.begin(), room.end(), '\n'), 3 + 6);
  // tandem score reads the skeleton CSV.
  const std::string sk = (dir / "front" / "skeleton.csv").string();
  std::vector<std::string_view> score = {"--expert", sk, "--user", sk};
  EXPECT_EQ(cli::runScore(score), cli::kExitOk);
  fs::remove_all(dir);
}

// The number after "key": in a JSON text (-1 when absent).
double jsonNumberAfter(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  return at == std::string::npos ? -1 : std::stod(json.substr(at + key.size() + 3));
}

TEST(SimulateCommand, TruthJsonHoldsTheRepetitionsThatScoreCounts) {
  const fs::path dir = fs::temp_directory_path() / "tandem-simulate-reps";
  fs::remove_all(dir);
  const std::string expertDir = (dir / "expert").string(), userDir = (dir / "user").string();
  ASSERT_EQ(simulate({"--exercise", "bar-curl", "--seconds", "10", "--skeleton-only", "--sensors",
                      "front", "--seed", "1", "--out", expertDir}),
            cli::kExitOk);
  ASSERT_EQ(simulate({"--exercise", "bar-curl", "--seconds", "13", "--skeleton-only", "--sensors",
                      "front", "--seed", "3", "--out", userDir}),
            cli::kExitOk);
  const std::string truth = test::readFile(dir / "user" / "truth.json");
  const double reps = jsonNumberAfter(truth, "repetitions");
  EXPECT_GE(reps, 2);  // 13 s of curls of 3.4-5 s each, the last one cut short
  EXPECT_NE(truth.find("\"left elbow flexion\":["), std::string::npos);
  const std::string e = (dir / "expert" / "front" / "skeleton.csv").string();
  const std::string u = (dir / "user" / "front" / "skeleton.csv").string();
  std::vector<std::string_view> score = {"--expert", e, "--user", u, "--json"};
  testing::internal::CaptureStdout();
  EXPECT_EQ(cli::runScore(score), cli::kExitOk);
  const std::string json = testing::internal::GetCapturedStdout();
  EXPECT_EQ(jsonNumberAfter(json, "reps"), reps) << json;
  EXPECT_NE(json.find("\"rom\":{\"left elbow flexion\":{\"reached\":"), std::string::npos)
      << json;
  fs::remove_all(dir);
}

TEST(SimulateCommand, ListsAndRefusesBadArguments) {
  EXPECT_EQ(simulate({"--list"}), cli::kExitOk);
  EXPECT_EQ(simulate({"--exercise", "moonwalk", "--out", "/tmp/x"}), cli::kExitBadInput);
  EXPECT_EQ(simulate({"--exercise", "marching"}), cli::kExitBadInput);  // no --out
  EXPECT_EQ(simulate({"--exercise", "marching", "--sensors", "front,1,2", "--out", "/tmp/x"}),
            cli::kExitBadInput);
  EXPECT_EQ(simulate({"--exercise", "marching", "--sensors", "ceiling", "--out", "/tmp/x"}),
            cli::kExitBadInput);
  EXPECT_EQ(simulate({"--exercise", "marching", "--stature", "3", "--out", "/tmp/x"}),
            cli::kExitBadInput);
}

}  // namespace
}  // namespace tandem
