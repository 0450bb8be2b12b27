// Power cuts (SPEC §12): a child process writing sessions, or installing routines, is killed
// with SIGKILL at a random moment, over and over. After every kill: the database opens and passes
// PRAGMA integrity_check, every session whose commit the child reported is there unchanged, and
// every row is a whole session; the routine library holds only whole, valid routines.
// SIGKILL loses what the process had not handed to the kernel; a real power cut also loses what
// the kernel had not written, which synchronous=FULL and the fsyncs of the install cover (not
// exercised here: that needs a disk that drops unsynced writes). For the same reason the files live
// on a memory file system where there is one (/dev/shm): a kill sees the same kernel state there,
// and a thousand kills take seconds instead of waiting on a shared disk's fsyncs.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

#include "bundle/bundle_sign.hpp"
#include "bundle/routine_check.hpp"
#include "core/routine_file.hpp"
#include "io/atomic_file.hpp"
#include "io/sha256.hpp"
#include "store/session_writer.hpp"
#include "store_fixtures.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;
constexpr int kKills = 1000;  // per test
constexpr std::int64_t kFirstStartMs = 1'765'000'000'000;

fs::path scratch(const std::string& name) {
  std::error_code ec;
  if (fs::is_directory("/dev/shm", ec)) {
    const auto dir = fs::path("/dev/shm") / ("tandem-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(dir, ec);
    if (fs::create_directories(dir, ec)) return dir;
  }
  return test::scratchDir(name);
}

// Runs child() in a forked process and kills it after a random delay: counted from the fork, or,
// when waitFor > 0, from the moment the child reported its first waitFor bytes (a commit or an
// install done), so that kills land amid the writes however slow the machine is. Returns what the
// child wrote to the pipe before dying.
std::string killAtRandom(std::mt19937& rng, int maxDelayUs, std::size_t waitFor,
                         const std::function<void(int)>& child) {
  int fds[2];
  if (::pipe(fds) != 0) return "pipe failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string out;
  char buf[4096];
  while (out.size() < waitFor) {
    const ssize_t n = ::read(fds[0], buf, waitFor - out.size());
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  std::uniform_int_distribution<int> delay(0, maxDelayUs);
  ::usleep(static_cast<useconds_t>(delay(rng)));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  return out;
}

TEST(PowerCut, SessionsSurviveSigkillAtRandomMoments) {
  const auto dir = scratch("powercut-db");
  const std::string path = store::sessionDbPath(dir.string());
  ASSERT_TRUE(store::SessionDb::open(path));
  std::mt19937 rng(20261215);
  std::set<std::uint64_t> reported;
  std::size_t rowsSeen = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int iteration = 0; iteration < kKills; ++iteration) {
    const std::uint64_t first = static_cast<std::uint64_t>(iteration) * 10'000;
    const std::string heard = killAtRandom(rng, 8'000, iteration % 4 == 1 ? 8 : 0, [&](int out) {
      auto w =
          store::SessionWriter::start(path, 4, [out](std::int64_t, const store::SessionRecord& s) {
            // The session's number, once its commit returned.
            const auto k = static_cast<std::uint64_t>((s.startUnixMs - kFirstStartMs) / 60'000);
            [[maybe_unused]] auto n = ::write(out, &k, sizeof k);
          });
      if (!w) ::_exit(3);
      for (std::uint64_t k = first;; ++k) {
        while (!(*w)->submit(test::sessionNumber(k))) std::this_thread::yield();
      }
    });
    ASSERT_EQ(heard.size() % sizeof(std::uint64_t), 0u);
    for (std::size_t i = 0; i < heard.size(); i += 8) {
      std::uint64_t k = 0;
      std::memcpy(&k, heard.data() + i, 8);
      reported.insert(k);
    }
    auto db = store::SessionDb::open(path, store::SessionDb::Mode::ReadOnly);
    ASSERT_TRUE(db) << "after kill " << iteration << ": " << db.error().message;
    auto check = db->integrityCheck();
    ASSERT_TRUE(check && *check == "ok")
        << "after kill " << iteration << ": " << (check ? *check : check.error().message);
    auto rows = db->sessions();
    ASSERT_TRUE(rows) << "after kill " << iteration << ": " << rows.error().message;
    std::set<std::uint64_t> stored;
    for (const store::StoredSession& s : *rows) {
      const auto k = static_cast<std::uint64_t>((s.record.startUnixMs - kFirstStartMs) / 60'000);
      ASSERT_EQ(s.record, test::sessionNumber(k)) << "row " << s.id << " changed";
      stored.insert(k);
    }
    for (std::uint64_t k : reported) {
      ASSERT_TRUE(stored.contains(k)) << "committed session " << k << " lost at kill " << iteration;
    }
    rowsSeen = rows->size();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "%d kills while writing sessions in %.1f s: %zu sessions reported committed, %zu rows, "
      "none lost or changed\n",
      kKills, seconds, reported.size(), rowsSeen);
  // Every fourth kill waited for a commit, so at least that many were reported.
  EXPECT_GE(reported.size(), static_cast<std::size_t>(kKills) / 4);
  fs::remove_all(dir);
}

TEST(PowerCut, RoutineInstallsLeaveOnlyWholeValidRoutines) {
  const auto root = scratch("powercut-lib");
  constexpr std::uint32_t kVersions = 12;
  const auto key = *bundle::generateKeyPair();
  // Bundle v holds arm-raise and squat at version v, each with its own frames (distinct bytes).
  std::map<std::pair<std::string, std::uint32_t>, std::string> expected;
  for (std::uint32_t v = 1; v <= kVersions; ++v) {
    std::vector<std::string> sources;
    for (const std::string id : {"arm-raise", "squat"}) {
      const std::string bytes = test::routineFile(test::makeRoutine(id, v, 30 + v));
      expected[{id, v}] = bytes;
      const auto src = root / "src" / (id + "-" + std::to_string(v) + ".routine");
      fs::create_directories(src.parent_path());
      test::writeFile(src, bytes);
      sources.push_back(src.string());
    }
    const auto out = root / ("stick" + std::to_string(v)) / "tandem" / "routines";
    auto signedBundle = bundle::signBundle(key.secretKey, sources, out.string(),
                                           bundle::routineFileCheck(), kMaxRoutineFileBytes);
    ASSERT_TRUE(signedBundle) << signedBundle.error().message;
  }
  const std::string state = (root / "state").string();
  const bundle::ImportOptions options = bundle::boxImportOptions(state, "", {key.publicKey});
  {  // the bundles import when nothing interrupts them
    const auto r = bundle::importBundle((root / "stick1").string(), options);
    ASSERT_TRUE(r.ok()) << r.refused[0].file << ": " << r.refused[0].reason;
    fs::remove_all(options.routinesDir);
  }
  std::mt19937 rng(1215);
  std::size_t installsHeard = 0, leftovers = 0, rounds = 0;
  std::uint32_t lastSeen = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int iteration = 0; iteration < kKills; ++iteration) {
    const std::uint32_t from =
        bundle::installedVersion(options.routinesDir, "arm-raise", options).value_or(0);
    if (from == kVersions) {  // a fresh library for the next round of upgrades
      fs::remove_all(options.routinesDir);
      lastSeen = 0;
      ++rounds;
    }
    const std::string heard = killAtRandom(rng, 8'000, iteration % 4 == 1 ? 1 : 0, [&](int out) {
      for (std::uint32_t v = (from == kVersions ? 0 : from) + 1; v <= kVersions; ++v) {
        const auto r =
            bundle::importBundle((root / ("stick" + std::to_string(v))).string(), options);
        if (!r.ok()) ::_exit(4);
        [[maybe_unused]] auto n = ::write(out, "i", 1);
      }
    });
    installsHeard += heard.size();
    // Every routine file whole and valid, and one of the bundles' exact bytes.
    std::uint32_t armVersion = 0;
    if (fs::exists(options.routinesDir)) {
      for (const auto& e : fs::directory_iterator(options.routinesDir)) {
        const std::string name = e.path().filename().string();
        if (name.starts_with(io::kTemporaryPrefix)) {
          ++leftovers;  // ignored by the library, removed by the next import
          continue;
        }
        ASSERT_TRUE(name == "arm-raise.routine" || name == "squat.routine") << name;
        const std::string bytes = test::readFile(e.path());
        auto r = decodeRoutine(std::as_bytes(std::span(bytes.data(), bytes.size())), io::sha256Hex);
        ASSERT_TRUE(r) << "kill " << iteration << ": " << name << ": " << r.error().message;
        ASSERT_EQ(bytes, expected.at({r->id, r->version})) << name;
        if (r->id == "arm-raise") armVersion = r->version;
      }
    }
    ASSERT_GE(armVersion, lastSeen) << "an installed routine went back at kill " << iteration;
    lastSeen = armVersion;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "%d kills while installing routines in %.1f s: %zu bundle installs completed, %zu "
      "rounds of %u upgrades, %zu temporary files left by kills (ignored, then removed)\n",
      kKills, seconds, installsHeard, rounds, kVersions, leftovers);
  EXPECT_GE(installsHeard, static_cast<std::size_t>(kKills) / 4);
  fs::remove_all(root);
}

}  // namespace
}  // namespace tandem
