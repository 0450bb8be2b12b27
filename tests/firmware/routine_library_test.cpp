// The routine library (SPEC §9): the shipped folder and the box's own, a corrupt file refused
// with its reason while the others serve, a newer version of an id replacing the older.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/routine_file.hpp"
#include "io/binary_file.hpp"
#include "io/sha256.hpp"
#include "routines/library.hpp"
#include "run_command.hpp"

namespace tandem::routines {
namespace {

namespace fs = std::filesystem;

const fs::path kShipped = fs::path(TANDEM_SOURCE_DIR) / "firmware/routines";

Routine shipped(const std::string& id) {
  auto bytes = io::readBinaryFile((kShipped / (id + ".routine")).string(), kMaxRoutineFileBytes);
  EXPECT_TRUE(bytes);
  auto r = decodeRoutine(*bytes, io::sha256Hex);
  EXPECT_TRUE(r) << r.error().message;
  return *r;
}

void write(const fs::path& p, const std::vector<std::byte>& b) {
  ASSERT_TRUE(io::writeFileAtomically(p.string(), b));
}

TEST(RoutineLibrary, TheSixShippedRoutinesDecode) {
  const Library lib = loadLibrary({kShipped});
  EXPECT_TRUE(lib.refused.empty()) << lib.refused.front().reason;
  ASSERT_EQ(lib.routines.size(), 6u);
  for (const char* id :
       {"bar-curl", "horse-stance", "marching", "vertical-press", "brush-knee", "horse-mane"}) {
    const LibraryEntry* e = lib.find(id);
    ASSERT_NE(e, nullptr) << id;
    EXPECT_EQ(e->hash, contentHash(e->routine, io::sha256Hex));
    EXPECT_GE(e->routine.frames.size(), 150u) << id;  // two repetitions
    EXPECT_EQ(e->routine.steps.size(), 2u);
  }
  EXPECT_EQ(lib.longestFrames(), lib.find("brush-knee")->routine.frames.size());
}

TEST(RoutineLibrary, ACorruptFileIsRefusedWithItsReasonAndTheOthersServe) {
  const fs::path dir = test::scratchDir("library");
  const fs::path own = dir / "state/routines";
  fs::create_directories(own);
  auto good = encodeRoutine(shipped("marching"), io::sha256Hex);
  auto damaged = good;
  damaged[damaged.size() - 100] ^= std::byte{1};
  write(own / "damaged.routine", damaged);
  write(own / "short.routine", std::vector<std::byte>(good.begin(), good.begin() + 600));
  { std::ofstream(own / "notes.txt") << "not a routine, not read"; }
  fs::create_symlink(kShipped / "bar-curl.routine", own / "linked.routine");

  const Library lib = loadLibrary(libraryFolders(kShipped.string(), (dir / "state").string()));
  EXPECT_EQ(lib.routines.size(), 6u);
  ASSERT_EQ(lib.refused.size(), 3u);
  EXPECT_EQ(lib.refused[0].path, own / "damaged.routine");
  EXPECT_NE(lib.refused[0].reason.find("checksum mismatch"), std::string::npos);
  EXPECT_NE(lib.refused[1].reason.find("symbolic link"), std::string::npos);
  EXPECT_NE(lib.refused[2].reason.find("truncated"), std::string::npos);
}

TEST(RoutineLibrary, AHigherVersionOfAnIdServesAndTheOtherIsShadowed) {
  const fs::path dir = test::scratchDir("library-versions");
  fs::create_directories(dir / "state/routines");
  Routine newer = shipped("bar-curl");
  newer.version = 2;
  newer.name = "Bar curl (new)";
  write(dir / "state/routines/bar-curl-2.routine", encodeRoutine(newer, io::sha256Hex));
  Routine older = shipped("marching");
  fs::create_directories(dir / "ship");
  for (const auto& f : fs::directory_iterator(kShipped)) fs::copy(f.path(), dir / "ship");
  older.version = 1;
  older.name = "Marching (same version, the box's own)";
  write(dir / "state/routines/marching.routine", encodeRoutine(older, io::sha256Hex));

  const Library lib =
      loadLibrary(libraryFolders((dir / "ship").string(), (dir / "state").string()));
  ASSERT_EQ(lib.routines.size(), 6u);
  EXPECT_EQ(lib.find("bar-curl")->routine.version, 2u);
  EXPECT_EQ(lib.find("marching")->routine.name, older.name);  // a tie goes to the box's own
  ASSERT_EQ(lib.shadowed.size(), 2u);
  EXPECT_NE(lib.shadowed[0].reason.find("replaced by version 2"), std::string::npos);
}

TEST(RoutineLibrary, MissingFoldersAreAnEmptyLibrary) {
  const Library lib = loadLibrary({"/nonexistent/a", "/nonexistent/b"});
  EXPECT_TRUE(lib.routines.empty());
  EXPECT_TRUE(lib.refused.empty());
}

}  // namespace
}  // namespace tandem::routines
