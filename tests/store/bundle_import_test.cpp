// Signed routine bundles from a USB stick: a valid bundle from a trusted key installs; every
// hostile stick is refused with its exact reason, and the installed library is unchanged.

#include <gtest/gtest.h>

#include <map>

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "bundle/bundle_sign.hpp"
#include "bundle/routine_check.hpp"
#include "core/routine_file.hpp"
#include "io/sha256.hpp"
#include "store_fixtures.hpp"

namespace tandem::bundle {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    out[e.path().filename().string()] = test::readFile(e.path());
  }
  return out;
}

class BundleImport : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = test::scratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    trusted_ = *generateKeyPair();
    stranger_ = *generateKeyPair();
    stick_ = root_ / "stick";
    bundleDir_ = stick_ / "tandem" / "routines";
    state_ = root_ / "state";
    fs::create_directories(root_ / "src");
    // The library already holds another routine: a refused import must leave it untouched.
    fs::create_directories(state_ / "routines");
    test::writeFile(state_ / "routines" / "squat.routine",
                     test::routineFile(test::makeRoutine("squat", 1)));
    before_ = snapshot(state_ / "routines");
  }

  std::string source(const std::string& id, std::uint32_t version) {
    const auto path = root_ / "src" / (id + "-v" + std::to_string(version) + ".routine");
    test::writeFile(path, test::routineFile(test::makeRoutine(id, version)));
    return path.string();
  }

  void sign(const KeyPair& key, const std::vector<std::string>& sources) {
    auto b = signBundle(key.secretKey, sources, bundleDir_.string(), routineFileCheck(),
                        kMaxRoutineFileBytes);
    ASSERT_TRUE(b) << b.error().message;
  }

  // Writes a manifest by hand and signs it with key (what a tool with the key could produce).
  void signManifest(const std::string& manifest, const KeyPair& key) {
    test::writeFile(bundleDir_ / "manifest", manifest);
    test::writeFile(bundleDir_ / "manifest.sig",
                     encodeSignature(signDetached(manifest, key.secretKey)));
  }

  ImportReport import(std::uint64_t maxBytes = kMaxRoutineFileBytes) {
    ImportOptions o = boxImportOptions(state_.string(), "", {trusted_.publicKey});
    o.maxRoutineBytes = maxBytes;
    return importBundle(stick_.string(), o);
  }

  // The import refused exactly {file, reason} and changed nothing.
  void expectRefused(const ImportReport& r, const std::string& file, const std::string& reason) {
    EXPECT_TRUE(r.installed.empty());
    ASSERT_EQ(r.refused.size(), 1u)
        << (r.refused.empty() ? "" : r.refused[1 % r.refused.size()].reason);
    EXPECT_EQ(r.refused[0].file, file);
    EXPECT_EQ(r.refused[0].reason, reason);
    EXPECT_EQ(snapshot(state_ / "routines"), before_);
  }

  fs::path root_, stick_, bundleDir_, state_;
  KeyPair trusted_, stranger_;
  std::map<std::string, std::string> before_;
};

TEST_F(BundleImport, AValidBundleFromATrustedKeyInstalls) {
  const std::string src = source("arm-raise", 2);
  sign(trusted_, {src});
  const ImportReport r = import();
  ASSERT_TRUE(r.ok()) << r.refused[0].file << ": " << r.refused[0].reason;
  EXPECT_EQ(r.installed, std::vector<std::string>{"arm-raise"});
  EXPECT_EQ(test::readFile(state_ / "routines" / "arm-raise.routine"), test::readFile(src));
  EXPECT_EQ(test::readFile(state_ / "routines" / "squat.routine"), before_["squat.routine"]);
  // The same bundle again is no downgrade.
  EXPECT_TRUE(import().ok());
}

// The import's clean-up of temporaries a power cut left in the routine folder spares the file
// the kiosk's recorder is writing this moment (its writer, named in it, still runs).
TEST_F(BundleImport, TheCleanUpSparesATemporaryWhoseWriterStillRuns) {
  const fs::path lib = state_ / "routines";
  const std::string inFlight = ".tmp-" + std::to_string(::getpid()) + "-0-recorded.routine";
  const std::string leftOver = ".tmp-999999999-0-old.routine";  // no such process
  test::writeFile(lib / inFlight, "being written");
  test::writeFile(lib / leftOver, "left by a power cut");
  const std::string src = source("arm-raise", 2);
  sign(trusted_, {src});
  ASSERT_TRUE(import().ok());
  EXPECT_TRUE(fs::exists(lib / inFlight)) << "the recorder's file in flight was deleted";
  EXPECT_FALSE(fs::exists(lib / leftOver));
  fs::remove(lib / inFlight);
}

TEST_F(BundleImport, AValidBundleSignedByAnotherKeyDoesNot) {
  sign(stranger_, {source("arm-raise", 2)});
  expectRefused(import(), "manifest.sig",
                "unknown key " + io::toHex(stranger_.publicKey).substr(0, 16) +
                    "... (not in import.trusted_keys)");
}

TEST_F(BundleImport, ABadSignatureIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  std::string sig = test::readFile(bundleDir_ / "manifest.sig");
  sig[10] = sig[10] == '0' ? '1' : '0';
  test::writeFile(bundleDir_ / "manifest.sig", sig);
  expectRefused(import(), "manifest.sig", "bad signature");
}

TEST_F(BundleImport, AManifestEditedAfterSigningIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  std::string m = test::readFile(bundleDir_ / "manifest");
  m.replace(m.find(" 2 "), 3, " 9 ");
  test::writeFile(bundleDir_ / "manifest", m);
  expectRefused(import(), "manifest.sig", "bad signature");
}

TEST_F(BundleImport, AMissingSignatureIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  fs::remove(bundleDir_ / "manifest.sig");
  expectRefused(import(), "manifest.sig", "missing signature");
}

TEST_F(BundleImport, AMissingManifestIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  fs::remove(bundleDir_ / "manifest");
  expectRefused(import(), "manifest", "missing manifest");
}

TEST_F(BundleImport, ATruncatedRoutineIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  const auto f = bundleDir_ / "arm-raise-v2.routine";
  const auto size = fs::file_size(f);
  fs::resize_file(f, size - 100);
  expectRefused(
      import(), "arm-raise-v2.routine",
      "truncated (" + std::to_string(size - 100) + " of " + std::to_string(size) + " bytes)");
}

TEST_F(BundleImport, AnOversizedRoutineIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  const auto size = fs::file_size(bundleDir_ / "arm-raise-v2.routine");
  expectRefused(import(1000), "arm-raise-v2.routine",
                "oversized (" + std::to_string(size) + " bytes, at most 1000)");
}

TEST_F(BundleImport, AnOversizedUnlistedFileIsNeverRead) {
  sign(trusted_, {source("arm-raise", 2)});
  // 8 GiB, sparse: a reader that slurped it would run out of memory.
  const auto big = bundleDir_ / "huge.routine";
  test::writeFile(big, "");
  fs::resize_file(big, 8ull << 30);
  expectRefused(import(), "huge.routine", "not listed in the signed manifest");
}

TEST_F(BundleImport, TooManyFilesAreRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  for (int k = 0; k < 70; ++k) test::writeFile(bundleDir_ / ("x" + std::to_string(k)), "x");
  expectRefused(import(), "tandem/routines", "too many files (more than 66)");
}

TEST_F(BundleImport, PathTraversalInAManifestNameIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  std::string m = test::readFile(bundleDir_ / "manifest");
  m.replace(m.find("arm-raise-v2.routine"), 20, "../../etc/passwd.rou");
  signManifest(m, trusted_);
  expectRefused(import(), "manifest",
                "manifest line 3: path traversal in name \"../../etc/passwd.rou\"");
}

TEST_F(BundleImport, ASymlinkInTheBundleIsRefusedNotFollowed) {
  sign(trusted_, {source("arm-raise", 2)});
  fs::create_symlink("/etc/shadow", bundleDir_ / "shadow.routine");
  expectRefused(import(), "shadow.routine", "symlink (not followed)");
}

TEST_F(BundleImport, AListedRoutineThatIsASymlinkIsRefused) {
  const std::string src = source("arm-raise", 2);
  sign(trusted_, {src});
  fs::remove(bundleDir_ / "arm-raise-v2.routine");
  fs::create_symlink(src, bundleDir_ / "arm-raise-v2.routine");  // even to the right bytes
  expectRefused(import(), "arm-raise-v2.routine", "symlink (not followed)");
}

TEST_F(BundleImport, ASymlinkedRoutinesFolderIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  fs::rename(bundleDir_, root_ / "elsewhere");
  fs::create_directory_symlink(root_ / "elsewhere", bundleDir_);
  expectRefused(import(), "tandem/routines", "no routines folder, or not a plain folder");
}

TEST_F(BundleImport, AFifoIsRefusedWithoutBlocking) {
  sign(trusted_, {source("arm-raise", 2)});
  ASSERT_EQ(::mkfifo((bundleDir_ / "pipe.routine").c_str(), 0644), 0);
  expectRefused(import(), "pipe.routine", "FIFO");
}

TEST_F(BundleImport, AListedRoutineThatIsAFifoIsRefusedWithoutBlocking) {
  sign(trusted_, {source("arm-raise", 2)});
  fs::remove(bundleDir_ / "arm-raise-v2.routine");
  ASSERT_EQ(::mkfifo((bundleDir_ / "arm-raise-v2.routine").c_str(), 0644), 0);
  expectRefused(import(), "arm-raise-v2.routine", "FIFO");
}

TEST_F(BundleImport, ADeviceNodeIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  // /dev/null's numbers (1, 3); creating a node needs CAP_MKNOD.
  if (::mknod((bundleDir_ / "null.routine").c_str(), S_IFCHR | 0644, makedev(1, 3)) != 0) {
    GTEST_SKIP() << "mknod needs CAP_MKNOD, which this test runs without";
  }
  expectRefused(import(), "null.routine", "device node");
}

TEST_F(BundleImport, ARoutineThatFailsValidationIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  // A routine whose checksum is right but whose frame time runs backwards: signed with the
  // trusted key, so only the routine decoder can refuse it.
  Routine r = test::makeRoutine("arm-raise", 2);
  r.frames[5].timestampUs = r.frames[3].timestampUs;
  const std::string bad = test::routineFile(r);
  const auto bytes = std::as_bytes(std::span(bad.data(), bad.size()));
  const auto why = decodeRoutine(bytes, io::sha256Hex);
  ASSERT_FALSE(why);
  test::writeFile(bundleDir_ / "arm-raise-v2.routine", bad);
  Manifest m;
  m.key = trusted_.publicKey;
  m.routines.push_back({"arm-raise-v2.routine", 2, bad.size(), io::sha256(bytes)});
  signManifest(encodeManifest(m), trusted_);
  expectRefused(import(), "arm-raise-v2.routine", "not a valid routine: " + why.error().message);
}

TEST_F(BundleImport, ADowngradeIsRefused) {
  sign(trusted_, {source("squat", 1), source("arm-raise", 3)});
  ASSERT_TRUE(import().ok());
  before_ = snapshot(state_ / "routines");
  fs::remove_all(bundleDir_);
  sign(trusted_, {source("arm-raise", 2)});
  expectRefused(import(), "arm-raise-v2.routine",
                "downgrade: installed version 3, this bundle has 2");
}

TEST_F(BundleImport, AFileTheManifestDoesNotListIsRefused) {
  sign(trusted_, {source("arm-raise", 2)});
  test::writeFile(bundleDir_ / "extra.routine", test::routineFile(test::makeRoutine("extra", 1)));
  expectRefused(import(), "extra.routine", "not listed in the signed manifest");
}

TEST_F(BundleImport, AFileSwappedAfterSigningIsRefusedByItsHash) {
  sign(trusted_, {source("arm-raise", 2)});
  std::string bytes = test::readFile(bundleDir_ / "arm-raise-v2.routine");
  bytes[bytes.size() - 3] = static_cast<char>(bytes[bytes.size() - 3] ^ 1);
  test::writeFile(bundleDir_ / "arm-raise-v2.routine", bytes);
  expectRefused(import(), "arm-raise-v2.routine", "SHA-256 does not match the manifest");
}

TEST_F(BundleImport, AStickWithoutABundleSaysSo) {
  fs::create_directories(stick_);
  expectRefused(import(), "tandem", "no tandem folder on the stick, or not a plain folder");
}

TEST(BundleManifest, RoundTripsAndRefusesNonsense) {
  Manifest m;
  m.key.fill(7);
  m.routines.push_back({"a.routine", 3, 1234, {}});
  const std::string text = encodeManifest(m);
  auto back = decodeManifest(text);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->routines[0].file, "a.routine");
  EXPECT_EQ(back->routines[0].version, 3u);
  EXPECT_EQ(back->routines[0].bytes, 1234u);
  EXPECT_EQ(decodeManifest(text.substr(0, text.size() - 4)).error().message,
            "manifest is truncated (no \"end\" line)");
  EXPECT_EQ(decodeManifest("tandem-bundle 2\n").error().message,
            "manifest line 1: not a tandem bundle manifest (expected \"tandem-bundle 1\")");
  EXPECT_EQ(fileNameProblem("..").value(), "path traversal in name");
  EXPECT_EQ(fileNameProblem("a/b").value(), "path traversal in name");
  EXPECT_EQ(fileNameProblem(".hidden").value(), "hidden name");
  EXPECT_FALSE(fileNameProblem("bar-curl.routine"));
}

}  // namespace
}  // namespace tandem::bundle
