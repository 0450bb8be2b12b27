#include "io/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tandem::io {
namespace {

Error osError(const std::string& what) {
  const int e = errno;
  return Error{e == EACCES || e == EPERM ? ErrorCode::Permission : ErrorCode::Io,
               what + ": " + std::strerror(e)};
}

Result<void> writeAll(int fd, std::span<const std::byte> bytes, const std::string& shown) {
  std::size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + off, bytes.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      return std::unexpected(osError(shown + ": write"));
    }
    off += static_cast<std::size_t>(n);
  }
  return {};
}

Result<void> fsyncParentOf(const std::string& path) {
  std::string parent = path;
  while (parent.size() > 1 && parent.back() == '/') parent.pop_back();
  const auto slash = parent.rfind('/');
  parent = slash == std::string::npos ? "." : (slash == 0 ? "/" : parent.substr(0, slash));
  const int fd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return std::unexpected(osError(parent + ": cannot open the folder"));
  const bool ok = ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  errno = err;
  if (!ok) return std::unexpected(osError(parent + ": fsync"));
  return {};
}

// The writer of ".tmp-<pid>-..." still runs (the recorder in the kiosk while `tandem import`
// cleans the same folder): its file is in flight, not left by a power cut.
bool writerRunning(std::string_view name) {
  name.remove_prefix(kTemporaryPrefix.size());
  std::uint64_t pid = 0;
  std::size_t digits = 0;
  while (digits < name.size() && digits < 10 && name[digits] >= '0' && name[digits] <= '9')
    pid = pid * 10 + static_cast<std::uint64_t>(name[digits++] - '0');
  if (digits == 0 || digits == name.size() || name[digits] != '-' || pid == 0 ||
      pid > 0x3fffffff)
    return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

Result<DirFd> DirFd::open(const std::string& path, bool create) {
  if (create) {
    if (::mkdir(path.c_str(), 0755) == 0) {
      // A new folder is durable only once its entry in the parent is.
      if (auto synced = fsyncParentOf(path); !synced) return std::unexpected(synced.error());
    } else if (errno != EEXIST) {
      return std::unexpected(osError(path + ": cannot create the folder"));
    }
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return std::unexpected(osError(path + ": cannot open the folder"));
  return DirFd(fd, path);
}

Result<DirFd> DirFd::openAt(int parent, const std::string& name, const std::string& shown) {
  const int fd = ::openat(parent, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return std::unexpected(osError(shown + ": cannot open the folder"));
  return DirFd(fd, shown);
}

DirFd& DirFd::operator=(DirFd&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    o.fd_ = -1;
  }
  return *this;
}

DirFd::~DirFd() {
  if (fd_ >= 0) ::close(fd_);
}

Result<void> fsyncDir(const DirFd& dir) {
  if (::fsync(dir.fd()) != 0) return std::unexpected(osError(dir.path() + ": fsync"));
  return {};
}

Result<void> syncFileSystem(const DirFd& dir) {
  if (::syncfs(dir.fd()) != 0) return std::unexpected(osError(dir.path() + ": syncfs"));
  return {};
}

Result<void> writeFileAtomically(const DirFd& dir, const std::string& name,
                                 std::span<const std::byte> bytes, bool secret) {
  static std::atomic<unsigned> counter{0};
  const std::string tmp = std::string(kTemporaryPrefix) + std::to_string(::getpid()) + "-" +
                          std::to_string(counter.fetch_add(1)) + "-" + name;
  const std::string shown = dir.path() + "/" + name;
  const int fd =
      ::openat(dir.fd(), tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
               secret ? 0600 : 0644);
  if (fd < 0) return std::unexpected(osError(shown + ": cannot create a temporary file"));
  auto r = writeAll(fd, bytes, shown);
  if (r && ::fsync(fd) != 0) r = std::unexpected(osError(shown + ": fsync"));
  if (::close(fd) != 0 && r) r = std::unexpected(osError(shown + ": close"));
  if (r && ::renameat(dir.fd(), tmp.c_str(), dir.fd(), name.c_str()) != 0) {
    r = std::unexpected(osError(shown + ": rename"));
  }
  if (!r) {
    ::unlinkat(dir.fd(), tmp.c_str(), 0);
    return r;
  }
  return fsyncDir(dir);
}

Result<void> writeFileAtomically(const DirFd& dir, const std::string& name, std::string_view text,
                                 bool secret) {
  return writeFileAtomically(dir, name, std::as_bytes(std::span(text.data(), text.size())), secret);
}

Result<std::string> readWholeFile(const std::string& path, std::size_t maxBytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return std::unexpected(osError(path));
  struct stat st {};
  std::string out;
  Result<std::string> r =
      std::unexpected(Error{ErrorCode::BadInput, path + ": not a regular file"});
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    if (static_cast<std::uint64_t>(st.st_size) > maxBytes) {
      r = std::unexpected(Error{ErrorCode::BadInput,
                                path + ": larger than " + std::to_string(maxBytes) + " bytes"});
    } else {
      out.resize(static_cast<std::size_t>(st.st_size));
      std::size_t got = 0;
      while (got < out.size()) {
        const ssize_t n = ::read(fd, out.data() + got, out.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        got += static_cast<std::size_t>(n);
      }
      if (got == out.size()) {
        r = std::move(out);
      } else {
        r = std::unexpected(osError(path + ": read"));
      }
    }
  }
  ::close(fd);
  return r;
}

Result<void> createFolders(const std::string& path) {
  std::string so_far;
  std::size_t at = 0;
  while (at <= path.size()) {
    const std::size_t slash = path.find('/', at);
    const std::size_t end = slash == std::string::npos ? path.size() : slash;
    so_far = path.substr(0, end);
    at = end + 1;
    struct stat st {};
    if (so_far.empty() || (::stat(so_far.c_str(), &st) == 0 && S_ISDIR(st.st_mode))) continue;
    auto d = DirFd::open(so_far, true);
    if (!d) return std::unexpected(d.error());
  }
  return {};
}

std::size_t removeStaleTemporaries(const DirFd& dir) {
  const int fd = ::dup(dir.fd());
  if (fd < 0) return 0;
  DIR* d = ::fdopendir(fd);
  if (!d) {
    ::close(fd);
    return 0;
  }
  ::rewinddir(d);
  std::size_t removed = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string_view n(e->d_name);
    if (n.starts_with(kTemporaryPrefix) && !writerRunning(n) &&
        ::unlinkat(dir.fd(), e->d_name, 0) == 0) {
      ++removed;
    }
  }
  ::closedir(d);
  return removed;
}

}  // namespace tandem::io
