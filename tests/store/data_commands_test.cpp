// The technician's commands as a person runs them: keygen, sign, import (JSON and exit code),
// users, export.

#include <gtest/gtest.h>

#include "run_command.hpp"
#include "store/session_db.hpp"
#include "store_fixtures.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;

TEST(DataCommands, KeygenSignImportFromATrustedKeyAndRefuseAnother) {
  const auto dir = test::freshDir("commands-import");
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

  test::writeBytes(dir / "bar-curl.routine", test::routineFile(test::makeRoutine("bar-curl", 1)));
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
  const auto dir = test::freshDir("commands-users");
  const std::string state = "--state " + dir.string() + "/state";
  fs::create_directories(dir / "state");
  EXPECT_EQ(test::runTandem("users add Maria " + state).exitCode, 0);
  auto dup = test::runTandem("users add maria " + state);
  EXPECT_EQ(dup.exitCode, 2);
  EXPECT_EQ(dup.err, "tandem users: a profile named \"maria\" exists\n");
  EXPECT_EQ(test::runTandem("users rename Maria \"Maria S.\" " + state).exitCode, 0);
  auto list = test::runTandem("users list --json " + state);
  EXPECT_EQ(list.out, "[{\"id\":1,\"name\":\"Guest\"},{\"id\":2,\"name\":\"Maria S.\"}]\n");
  {
    auto db = store::SessionDb::open(store::sessionDbPath((dir / "state").string()));
    ASSERT_TRUE(db);
    for (std::uint64_t k = 0; k < 3; ++k) ASSERT_TRUE(db->insertSession(test::sessionNumber(k, 2)));
  }
  fs::create_directories(dir / "stick");  // the mount point; export/ is made, a missing mount not
  auto ex = test::runTandem("export --json --to " + dir.string() + "/stick/export " + state);
  EXPECT_EQ(ex.exitCode, 0) << ex.err;
  EXPECT_EQ(ex.out, "{\"to\":\"" + dir.string() +
                        "/stick/export\",\"sessions\":3,\"files\":[\"2-Maria_S.-arm-raise.csv\"],"
                        "\"synced\":\"yes\"}\n");
  EXPECT_TRUE(fs::exists(dir / "stick" / "export" / "README.txt"));
  EXPECT_EQ(test::runTandem("export " + state).exitCode, 2);
}

}  // namespace
}  // namespace tandem
