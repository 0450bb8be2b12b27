// The technician's commands as a person runs them: keygen, sign, import (JSON and exit code),
// users, export.

#include <gtest/gtest.h>

#include <fstream>

#include "run_command.hpp"
#include "store_fixtures.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;

TEST(DataCommands, KeygenSignImportFromATrustedKeyAndRefuseAnother) {
  const auto dir = test::scratchDir("commands-import");
  const std::string d = dir.string();
  ASSERT_EQ(
      test::runTandem("keygen --secret " + d + "/tech.key --public " + d + "/tech.pub").exitCode,
      0);
  ASSERT_EQ(
      test::runTandem("keygen --secret " + d + "/other.key --public " + d + "/other.pub").exitCode,
      0);
  EXPECT_EQ(fs::status(dir / "tech.key").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  auto again = test::runTandem("keygen --secret " + d + "/tech.key --public " + d + "/x.pub");
  EXPECT_EQ(again.exitCode, 2);
  EXPECT_NE(again.err.find("exists; not overwritten"), std::string::npos) << again.err;

  test::writeFile(dir / "bar-curl.routine", test::routineFile(test::makeRoutine("bar-curl", 1)));
  auto sign = test::runTandem("sign --secret " + d + "/tech.key --out " + d +
                              "/stick/tandem/routines " + d + "/bar-curl.routine");
  ASSERT_EQ(sign.exitCode, 0) << sign.err;
  auto ok = test::runTandem("import --json --from " + d + "/stick --state " + d +
                            "/state --trusted-key " + d + "/tech.pub");
  EXPECT_EQ(ok.exitCode, 0) << ok.err;
  EXPECT_EQ(ok.out, "{\"installed\":[\"bar-curl\"],\"refused\":[]}\n");
  EXPECT_TRUE(fs::exists(dir / "state" / "routines" / "bar-curl.routine"));

  auto refused = test::runTandem("import --json --from " + d + "/stick --state " + d +
                                 "/state2 --trusted-key " + d + "/other.pub");
  EXPECT_EQ(refused.exitCode, 1);
  EXPECT_TRUE(refused.out.starts_with(
      "{\"installed\":[],\"refused\":[{\"file\":\"manifest.sig\",\"reason\":\"unknown key "))
      << refused.out;
  EXPECT_NE(refused.err.find("tandem import: refused manifest.sig: unknown key"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "state2" / "routines" / "bar-curl.routine"));
}

TEST(DataCommands, UsersAndExport) {
  const auto dir = test::scratchDir("commands-users");
  const std::string state = "--state " + dir.string() + "/state";
  fs::create_directories(dir / "state");
  EXPECT_EQ(test::runTandem("users add Maria " + state).exitCode, 0);
  auto dup = test::runTandem("users add maria " + state);
  EXPECT_EQ(dup.exitCode, 2);
  EXPECT_EQ(dup.err, "tandem users: a profile named \"maria\" exists\n");
  EXPECT_EQ(test::runTandem("users rename Maria \"Maria S.\" " + state).exitCode, 0);
  auto list = test::runTandem("users list --json " + state);
  EXPECT_EQ(list.out, "[{\"id\":1,\"name\":\"Guest\"},{\"id\":2,\"name\":\"Maria S.\"}]\n");
  const auto stored = test::storeSessions(dir / "state", 3, 2);
  ASSERT_TRUE(stored) << stored.error().message;
  fs::create_directories(dir / "stick");  // the mount point; export/ is made, a missing mount not
  // By default health data leaves the box only sealed: with no recipient configured, refused,
  // and nothing written.
  const std::string none = (dir / "none.toml").string();
  std::ofstream(none) << "# nothing about export\n";
  auto refused = test::runTandem("export --to " + dir.string() + "/stick/export " + state +
                                 " --config " + none);
  EXPECT_EQ(refused.exitCode, 1);
  EXPECT_NE(refused.err.find("refused: no [export] recipients"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir / "stick" / "export"));

  const std::string plain = (dir / "plain.toml").string();
  std::ofstream(plain) << "[export]\nplaintext = true\n";
  auto ex = test::runTandem("export --json --to " + dir.string() + "/stick/export " + state +
                            " --config " + plain);
  EXPECT_EQ(ex.exitCode, 0) << ex.err;
  // The routine's CSV, then the profile's report (its chart where EGL is).
  EXPECT_TRUE(ex.out.starts_with("{\"to\":\"" + dir.string() +
                                 "/stick/export\",\"sessions\":3,\"sealed\":false,\"files\":"
                                 "[\"2-Maria_S.-arm-raise.csv\",\"2-Maria_S.-report.csv\""))
      << ex.out;
  EXPECT_TRUE(ex.out.ends_with("],\"synced\":\"yes\"}\n")) << ex.out;
  EXPECT_TRUE(fs::exists(dir / "stick" / "export" / "2-Maria_S.-report.csv"));
  EXPECT_TRUE(fs::exists(dir / "stick" / "export" / "README.txt"));
  EXPECT_EQ(test::runTandem("export " + state).exitCode, 2);
}

// Sealed to the clinic's key: no byte of any file on the stick holds a profile's or a routine's
// name; `tandem unseal` with the clinic's secret key gives back the plaintext export's CSV.
TEST(DataCommands, ASealedExportIsUnreadableWithoutTheKeyAndUnsealsToTheCsv) {
  const auto dir = test::scratchDir("commands-sealed");
  const std::string d = dir.string();
  const std::string state = "--state " + d + "/state";
  const auto seeded = test::stateOfMariaAndThreeSessions(dir / "state");
  ASSERT_TRUE(seeded) << seeded.error().message;
  ASSERT_EQ(test::runTandem("keygen --secret " + d + "/clinic.secret --public " + d +
                            "/clinic.pub").exitCode,
            0);
  ASSERT_EQ(test::runTandem("keygen --secret " + d + "/other.secret --public " + d +
                            "/other.pub").exitCode,
            0);
  std::ofstream(d + "/sealed.toml") << "[export]\nrecipients = [\"" << d << "/clinic.pub\"]\n";
  std::ofstream(d + "/plain.toml") << "[export]\nplaintext = true\n";
  fs::create_directories(dir / "stick");
  auto ex = test::runTandem("export --json --to " + d + "/stick/export " + state + " --config " +
                            d + "/sealed.toml");
  ASSERT_EQ(ex.exitCode, 0) << ex.err;
  // The routine's report, then the profile's (CSV, and its chart where EGL is), each sealed.
  EXPECT_NE(ex.out.find("\"sealed\":true,\"files\":[\"report-001.sealed\",\"report-002.sealed\""),
            std::string::npos)
      << ex.out;
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "stick")) {
    if (!e.is_regular_file()) continue;
    ++files;
    const std::string bytes = test::readFile(e.path());
    const std::string name = e.path().filename().string();
    for (const std::string_view secret : {"Maria", "maria", "arm-raise", "arm_raise", "Guest"}) {
      EXPECT_EQ(bytes.find(secret), std::string::npos) << name << " holds " << secret;
      EXPECT_EQ(name.find(secret), std::string::npos) << name;
    }
  }
  EXPECT_GE(files, 3u);  // the sealed reports and the README

  auto wrong = test::runTandem("unseal --secret " + d + "/other.secret --out " + d + "/opened " +
                               d + "/stick/export/report-001.sealed");
  EXPECT_EQ(wrong.exitCode, 1);
  EXPECT_NE(wrong.err.find("not sealed to this key"), std::string::npos) << wrong.err;
  auto opened = test::runTandem("unseal --secret " + d + "/clinic.secret --out " + d +
                                "/opened " + d + "/stick/export/report-001.sealed");
  ASSERT_EQ(opened.exitCode, 0) << opened.err;
  ASSERT_EQ(test::runTandem("export --to " + d + "/plain " + state + " --config " + d +
                            "/plain.toml").exitCode,
            0);
  const std::string csv = test::readFile(dir / "opened" / "2-Maria-arm-raise.csv");
  EXPECT_FALSE(csv.empty());
  EXPECT_EQ(csv, test::readFile(dir / "plain" / "2-Maria-arm-raise.csv"));
  // The profile's report, sealed as the rest, opens to the same CSV as the plaintext export's.
  ASSERT_EQ(test::runTandem("unseal --secret " + d + "/clinic.secret --out " + d + "/opened " + d +
                            "/stick/export/report-002.sealed")
                .exitCode,
            0);
  const std::string report = test::readFile(dir / "opened" / "2-Maria-report.csv");
  EXPECT_NE(report.find(",Maria,arm-raise,"), std::string::npos) << report;
  EXPECT_EQ(report, test::readFile(dir / "plain" / "2-Maria-report.csv"));
}

}  // namespace
}  // namespace tandem
