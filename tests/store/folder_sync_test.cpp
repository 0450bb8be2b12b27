// A new folder is durable only once its entry in the parent is (SPEC §12): creating folders
// fsyncs each new folder's parent. This binary replaces fsync(2) with one that notes the folder
// it syncs (then syncs it), so the test sees which folders were synced.

#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "io/atomic_file.hpp"
#include "store_fixtures.hpp"

namespace {

std::mutex syncedLock;
std::vector<std::string> synced;

std::vector<std::string> takeSynced() {
  std::lock_guard g(syncedLock);
  return std::exchange(synced, {});
}

}  // namespace

extern "C" int fsync(int fd) {
  char link[64], path[PATH_MAX];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = ::readlink(link, path, sizeof path - 1);
  if (n > 0) {
    std::lock_guard g(syncedLock);
    synced.emplace_back(path, static_cast<std::size_t>(n));
  }
  return static_cast<int>(::syscall(SYS_fsync, fd));
}

namespace tandem {
namespace {

namespace fs = std::filesystem;

bool syncedFolder(const std::vector<std::string>& all, const fs::path& p) {
  const std::string want = fs::canonical(p).string();
  return std::find(all.begin(), all.end(), want) != all.end();
}

TEST(FolderSync, EachNewFolderIsSyncedInItsParent) {
  const fs::path base = test::scratchDir("folder-sync");
  takeSynced();
  ASSERT_TRUE(io::createFolders((base / "a" / "b" / "c").string()));
  const auto all = takeSynced();
  EXPECT_TRUE(syncedFolder(all, base)) << "the entry of a/ in its parent was not synced";
  EXPECT_TRUE(syncedFolder(all, base / "a")) << "the entry of b/ was not synced";
  EXPECT_TRUE(syncedFolder(all, base / "a" / "b")) << "the entry of c/ was not synced";
}

// The export's folder on a stick (DirFd::open with create) is new there too.
TEST(FolderSync, AFolderOpenedToBeCreatedIsSyncedInItsParentWhenNew) {
  const fs::path base = test::scratchDir("folder-sync-open");
  takeSynced();
  ASSERT_TRUE(io::DirFd::open((base / "export").string(), true));
  EXPECT_TRUE(syncedFolder(takeSynced(), base));
  // An existing folder is not new: nothing to make durable.
  ASSERT_TRUE(io::DirFd::open((base / "export").string(), true));
  EXPECT_FALSE(syncedFolder(takeSynced(), base));
}

}  // namespace
}  // namespace tandem
