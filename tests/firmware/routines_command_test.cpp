// `tandem routines` and `tandem config check` as a technician runs them.

#include <gtest/gtest.h>

#include <filesystem>

#include "run_command.hpp"

namespace tandem {
namespace {

using test::runTandem;

std::string shippedConfig(const std::string& dir) {
  const std::string path = dir + "/tandem.toml";
  test::writeFile(path, "[paths]\nroutines_dir = \"" TANDEM_SOURCE_DIR
                        "/firmware/routines\"\n"
                        "state_dir = \"" +
                            dir + "/state\"\n");
  return path;
}

TEST(RoutinesCommand, JsonListsNamePathFramesAndHash) {
  const std::string dir = test::scratchDir("routines-cmd");
  const auto r = runTandem("routines --json --config " + shippedConfig(dir));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(
      r.out.starts_with("[{\"name\":\"Bar curl\",\"id\":\"bar-curl\",\"version\":1,"
                        "\"path\":\"" TANDEM_SOURCE_DIR "/firmware/routines/bar-curl.routine\","
                        "\"frames\":"))
      << r.out;
  EXPECT_NE(r.out.find("\"name\":\"Parting the horse's mane\""), std::string::npos);
  EXPECT_NE(r.out.find("\"hash\":\""), std::string::npos);
}

TEST(RoutinesCommand, ACorruptFileInTheStateFolderIsReportedAndTheRestListed) {
  const std::string dir = test::scratchDir("routines-corrupt");
  std::filesystem::create_directories(dir + "/elsewhere/routines");
  test::writeFile(dir + "/elsewhere/routines/bad.routine", "tandem-routine 1\nid: x\n");
  const auto r =
      runTandem("routines --config " + shippedConfig(dir) + " --state " + dir + "/elsewhere");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("refused " + dir +
                       "/elsewhere/routines/bad.routine: the header has no "
                       "'end' line"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("Vertical press"), std::string::npos);
}

TEST(RoutinesCommand, MakeWritesADecodableRoutine) {
  const std::string dir = test::scratchDir("routines-make");
  const auto r = runTandem("routines make --exercise marching --out " + dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto show = runTandem("routines show " + dir + "/marching.routine --json");
  ASSERT_EQ(show.exitCode, 0) << show.err;
  EXPECT_NE(show.out.find("\"id\":\"marching\""), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("\"steps\":[{\"first\":0,"), std::string::npos) << show.out;
  // With the tracker's floor at each of its frames, measured through the tracker (format 4).
  EXPECT_NE(show.out.find("\"format\":4,\"tracker_live_floor_frames\":170,"), std::string::npos)
      << show.out;
}

TEST(ConfigCommand, CheckSaysOkOrListsTheErrorsWithExitCode2) {
  const std::string dir = test::scratchDir("config-cmd");
  test::writeFile(dir + "/good.toml", "[grading]\npalette = \"colour-blind\"\n");
  test::writeFile(dir + "/bad.toml",
                  "[grading]\npalette = \"rainbow\"\n[realtime]\nmlock = true\n");
  const auto good = runTandem("config check " + dir + "/good.toml");
  EXPECT_EQ(good.exitCode, 0) << good.err;
  EXPECT_NE(good.out.find("good.toml: ok"), std::string::npos);
  const auto bad = runTandem("config check " + dir + "/bad.toml");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find(dir + "/bad.toml:2: grading.palette: must be one of normal, colour-blind"),
            std::string::npos)
      << bad.err;
  EXPECT_NE(bad.err.find(dir + "/bad.toml:4: realtime.mlock: unknown key"), std::string::npos);
  EXPECT_EQ(runTandem("config check " + dir + "/missing.toml").exitCode, 2);
}

}  // namespace
}  // namespace tandem
