// tandem track: depth PNGs from tandem simulate in, one skeleton CSV row per frame out, the
// tracked joints near the simulation's truth; bad folders refused with exit code 2.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/command.hpp"
#include "core/skeleton_text.hpp"
#include "test_files.hpp"

namespace tandem::cli {
int runSimulate(std::span<const std::string_view> args);
int runTrack(std::span<const std::string_view> args);
}  // namespace tandem::cli

namespace tandem {
namespace {

namespace fs = std::filesystem;

int run(int (*cmd)(std::span<const std::string_view>),
        std::initializer_list<std::string_view> args) {
  std::vector<std::string_view> v(args);
  return cmd(v);
}

TEST(TrackCommand, TracksSimulatedDepthFrames) {
  const fs::path dir = fs::temp_directory_path() / ("tandem-track-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run(cli::runSimulate, {"--exercise", "horse-stance", "--sensors", "front", "--seconds",
                                   "1", "--seed", "3", "--out", dir.string()}),
            cli::kExitOk);
  const fs::path csv = dir / "tracked.csv";
  ASSERT_EQ(
      run(cli::runTrack, {"--depth", (dir / "front" / "depth").string(), "--out", csv.string()}),
      cli::kExitOk);
  auto tracked = decodeSkeletonText(test::readFile(csv), SkeletonFormat::TandemCsv);
  ASSERT_TRUE(tracked) << tracked.error().message;
  ASSERT_EQ(tracked->size(), 30u);
  // The truth file: time, then x, y, z, visible per joint.
  std::istringstream truth(test::readFile(dir / "front" / "truth.csv"));
  std::string line;
  std::size_t row = 0, near = 0, trackedJoints = 0;
  while (std::getline(truth, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    std::vector<float> v;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) v.push_back(std::stof(cell));
    ASSERT_EQ(v.size(), 1 + kJointCount * 4);
    const Skeleton& s = (*tracked)[row++];
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (s.state[j] != TrackingState::Tracked) continue;
      ++trackedJoints;
      const Vec3 t(v[1 + 4 * j], v[2 + 4 * j], v[3 + 4 * j]);
      near += (s.position[j] - t).norm() < 0.10f;
    }
  }
  EXPECT_EQ(row, 30u);
  EXPECT_GT(trackedJoints, 30u * 12u);
  EXPECT_GT(static_cast<double>(near), 0.9 * static_cast<double>(trackedJoints));
  fs::remove_all(dir);
}

TEST(TrackCommand, RefusesFoldersWithoutValidFramesAndMissingArguments) {
  const fs::path dir =
      fs::temp_directory_path() / ("tandem-track-empty-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_EQ(run(cli::runTrack, {"--depth", dir.string()}), cli::kExitBadInput);
  std::ofstream(dir / "000000.png") << "not a png";
  EXPECT_EQ(run(cli::runTrack, {"--depth", dir.string()}), cli::kExitBadInput);
  EXPECT_EQ(run(cli::runTrack, {"--depth", dir.string(), "--intrinsics", "1,2,3"}),
            cli::kExitBadInput);
  EXPECT_EQ(run(cli::runTrack, {}), cli::kExitBadInput);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tandem
