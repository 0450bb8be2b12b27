#pragma once
// Writing a file so that a power cut leaves either the old file or the whole new one: write a
// temporary file beside it, fsync it, rename it over the name, fsync the folder (the rename is
// only durable once the directory entry is). Temporary names start with ".tmp-", which readers
// of a folder ignore and removeStaleTemporaries() clears.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "core/result.hpp"

namespace tandem::io {

inline constexpr std::string_view kTemporaryPrefix = ".tmp-";

// A directory opened O_DIRECTORY|O_NOFOLLOW, closed on destruction.
class DirFd {
 public:
  static Result<DirFd> open(const std::string& path, bool create = false);
  static Result<DirFd> openAt(int parent, const std::string& name, const std::string& shown);
  DirFd(DirFd&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)) { o.fd_ = -1; }
  DirFd& operator=(DirFd&& o) noexcept;
  ~DirFd();
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }

 private:
  DirFd(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::string path_;
};

// Writes bytes to dir/name atomically and durably (mode 0644, or 0600 when secret).
Result<void> writeFileAtomically(const DirFd& dir, const std::string& name,
                                 std::span<const std::byte> bytes, bool secret = false);
Result<void> writeFileAtomically(const DirFd& dir, const std::string& name, std::string_view text,
                                 bool secret = false);
Result<void> fsyncDir(const DirFd& dir);
// syncfs(2) of the file system holding dir: everything written there is on the medium.
Result<void> syncFileSystem(const DirFd& dir);
// Reads a whole regular file of at most maxBytes (a named file the person gave: links followed).
Result<std::string> readWholeFile(const std::string& path, std::size_t maxBytes);
// mkdir -p, each folder it makes fsynced in its parent (a new folder is durable only then).
Result<void> createFolders(const std::string& path);
// Removes the ".tmp-*" files a power cut left in dir (not those of a writer still running: the
// names carry the writer's pid); returns how many.
std::size_t removeStaleTemporaries(const DirFd& dir);

}  // namespace tandem::io
