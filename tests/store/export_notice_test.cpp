// The kiosk's screen says what a stick's export did (SPEC §8): `tandem export` leaves its outcome
// in the state folder (store/export_status.hpp), refusals included, naming no one; the kiosk's
// watch reads it off the loop (store/export_watch.hpp) and the loop shows it once nobody trains.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <variant>

#include <gtest/gtest.h>

#include "demo/demo_run.hpp"
#include "sources/virtual_scene.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "run_command.hpp"
#include "store/export_status.hpp"
#include "store/export_watch.hpp"
#include "store_fixtures.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::optional<store::ExportStatus> statusIn(const fs::path& state) {
  std::ifstream in(state / store::kExportStatusFile);
  if (!in) return std::nullopt;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return store::decodeExportStatus(text);
}

TEST(ExportStatus, RoundTripsAndKeepsTheReasonToOneShortLine) {
  store::ExportStatus s{store::ExportOutcome::Sealed, 4, 17, ""};
  auto back = store::decodeExportStatus(store::encodeExportStatus(s));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->outcome, store::ExportOutcome::Sealed);
  EXPECT_EQ(back->reports, 4u);
  EXPECT_EQ(back->sessions, 17u);
  EXPECT_TRUE(back->reason.empty());

  std::string longReason = "the stick\nis full";
  for (int i = 0; i < 40; ++i) longReason += " and more";
  back = store::decodeExportStatus(
      store::encodeExportStatus({store::ExportOutcome::Failed, 0, 0, longReason}));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->outcome, store::ExportOutcome::Failed);
  EXPECT_LE(back->reason.size(), store::kExportReasonMax);
  EXPECT_EQ(back->reason.rfind("the stick is full and more", 0), 0u) << back->reason;
  EXPECT_EQ(back->reason.substr(back->reason.size() - 3), "...");

  EXPECT_FALSE(store::decodeExportStatus(""));
  EXPECT_FALSE(store::decodeExportStatus("tandem-export-status 1\noutcome maybe\n"));
  EXPECT_FALSE(store::decodeExportStatus("tandem-export-status 1\nreports 3\n"));
  EXPECT_FALSE(store::decodeExportStatus("tandem-export-status 1\noutcome sealed\nreports x\n"));
}

// The command leaves the outcome for the screen whatever it is: refused without recipients,
// sealed with them (the count of reports and sessions); no profile's or routine's name in it.
TEST(ExportStatus, TheExportCommandLeavesItsOutcomeInTheStateFolder) {
  const auto dir = test::scratchDir("export-status");
  const std::string d = dir.string();
  const std::string state = "--state " + d + "/state";
  const auto seeded = test::stateOfMariaAndThreeSessions(dir / "state");
  ASSERT_TRUE(seeded) << seeded.error().message;
  fs::create_directories(dir / "stick");
  std::ofstream(d + "/none.toml") << "# nothing about export\n";
  ASSERT_EQ(test::runTandem("export --to " + d + "/stick/export " + state + " --config " + d +
                            "/none.toml")
                .exitCode,
            1);
  auto refused = statusIn(dir / "state");
  ASSERT_TRUE(refused) << "a refused export left no status";
  EXPECT_EQ(refused->outcome, store::ExportOutcome::Refused);
  EXPECT_EQ(refused->reports, 0u);
  EXPECT_NE(refused->reason.find("[export] recipients"), std::string::npos) << refused->reason;

  ASSERT_EQ(test::runTandem("keygen --secret " + d + "/clinic.secret --public " + d + "/clinic.pub")
                .exitCode,
            0);
  std::ofstream(d + "/sealed.toml") << "[export]\nrecipients = [\"" << d << "/clinic.pub\"]\n";
  auto ex = test::runTandem("export --to " + d + "/stick/export " + state + " --config " + d +
                            "/sealed.toml");
  ASSERT_EQ(ex.exitCode, 0) << ex.err;
  auto sealed = statusIn(dir / "state");
  ASSERT_TRUE(sealed);
  EXPECT_EQ(sealed->outcome, store::ExportOutcome::Sealed);
  EXPECT_EQ(sealed->reports, 1u);
  EXPECT_EQ(sealed->sessions, 3u);
  const std::string bytes = test::readFile(dir / "state" / store::kExportStatusFile);
  for (const std::string_view name : {"Maria", "arm-raise", "Guest"})
    EXPECT_EQ(bytes.find(name), std::string::npos) << "the status names " << name;
}

TEST(ExportWatch, AStatusFromBeforeTheStartIsNoNewsAndANewOneIs) {
  const auto dir = test::scratchDir("export-watch");
  ASSERT_TRUE(store::writeExportStatus(dir.string(), {store::ExportOutcome::Plaintext, 2, 5, ""}));
  auto w = store::ExportWatch::start(dir.string(), 10);
  ASSERT_TRUE(w);
  store::ExportNotice n;
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE((*w)->latest(n, 0)) << "an old status was shown as new";
  ASSERT_TRUE(store::writeExportStatus(
      dir.string(), {store::ExportOutcome::Refused, 0, 0, "no clinic key is set up"}));
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!(*w)->latest(n, 0) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  EXPECT_EQ(n.version, 1u);
  EXPECT_EQ(n.outcome, store::ExportOutcome::Refused);
  EXPECT_EQ(n.reasonView(), "no clinic key is set up");
  EXPECT_FALSE((*w)->latest(n, n.version)) << "the same status twice";
}

// Through the loop: an export that ends while the kiosk idles is said on its screen at once, with
// the count and whether it was sealed.
TEST(ExportWatch, TheKiosksScreenSaysWhatWasExported) {
  const auto dir = test::scratchDir("export-screen");
  loop::SteadyClock clock;
  sources::SceneOptions so;
  so.placements = {"front"};
  auto scene = test::demoScene(clock, so);
  ASSERT_TRUE(scene);
  auto exports = store::ExportWatch::start(dir.string(), 10);
  ASSERT_TRUE(exports);
  test::InstantScreen screen;
  std::vector<Routine> routines{test::makeRoutine("arm-raise", 1, 60)};
  loop::LoopPorts ports;
  ports.sources = (*scene)->sources();
  ports.screen = &screen;
  ports.exports = exports->get();
  auto fl = loop::FrameLoop::create(clock, ports, routines, {});
  ASSERT_TRUE(fl);
  ASSERT_TRUE((*fl)->start());
  auto messageShown = [&](std::chrono::milliseconds within) {
    const auto deadline = std::chrono::steady_clock::now() + within;
    while (std::chrono::steady_clock::now() < deadline) {
      (*fl)->step();
      if ((*fl)->kiosk().state() == kiosk::State::Message &&
          (*fl)->kiosk().messageTopic() == kiosk::MessageTopic::StickExport)
        return true;
    }
    return false;
  };
  EXPECT_FALSE(messageShown(300ms)) << "nothing was exported yet";
  ASSERT_TRUE(store::writeExportStatus(dir.string(), {store::ExportOutcome::Sealed, 3, 12, ""}));
  ASSERT_TRUE(messageShown(5s)) << "the export was not said on the screen";
  const auto* m = std::get_if<display::MessageScreen>(&(*fl)->currentScreen());
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->title, "Exported to the stick");
  EXPECT_EQ(m->lines[0], "3 reports (12 sessions), sealed: only the clinic can open them.");
  (*fl)->stop();
}

}  // namespace
}  // namespace tandem
