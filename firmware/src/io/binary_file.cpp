#include "io/binary_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/atomic_file.hpp"

namespace tandem::io {
namespace {

std::unexpected<Error> osError(const std::string& what, int e) {
  const ErrorCode code = e == ENOENT                                 ? ErrorCode::NotFound
                         : (e == EACCES || e == EPERM || e == EROFS) ? ErrorCode::Permission
                                                                     : ErrorCode::Io;
  return fail(code, what + ": " + std::strerror(e));
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  int release() {
    const int f = fd_;
    fd_ = -1;
    return f;
  }

 private:
  int fd_;
};

}  // namespace

Result<std::vector<std::byte>> readBinaryFile(const std::string& path, std::size_t maxBytes) {
  // O_NONBLOCK: a FIFO planted under the name must not hang the reader; O_NOFOLLOW: no symlink.
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK));
  if (fd.get() < 0) {
    const int e = errno;
    if (e == ELOOP) return fail(ErrorCode::BadInput, path + ": a symbolic link, not a file");
    return osError(path, e);
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) return osError(path, errno);
  if (!S_ISREG(st.st_mode)) return fail(ErrorCode::BadInput, path + ": not a regular file");
  if (static_cast<std::size_t>(st.st_size) > maxBytes) {
    return fail(ErrorCode::BadInput, path + ": too large (" + std::to_string(st.st_size) +
                                         " bytes, at most " + std::to_string(maxBytes) + ")");
  }
  std::vector<std::byte> out(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  while (got < out.size()) {
    const ssize_t n = ::read(fd.get(), out.data() + got, out.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return osError(path, errno);
    if (n == 0) break;  // shrank while reading: what is there is decoded (and checked)
    got += static_cast<std::size_t>(n);
  }
  out.resize(got);
  return out;
}

Result<void> writeFileAtomically(const std::string& path, std::span<const std::byte> bytes) {
  const std::filesystem::path target(path);
  const std::filesystem::path folder =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  std::string temp = (folder / ("." + target.filename().string() + ".XXXXXX")).string();
  Fd fd(::mkostemp(temp.data(), O_CLOEXEC));
  if (fd.get() < 0) return osError(temp, errno);
  auto discard = [&](const std::string& what, int e) {
    ::unlink(temp.c_str());
    return osError(what, e);
  };
  std::size_t put = 0;
  while (put < bytes.size()) {
    const ssize_t n = ::write(fd.get(), bytes.data() + put, bytes.size() - put);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return discard(temp, errno);
    put += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd.get(), 0644) != 0) return discard(temp, errno);
  if (::fsync(fd.get()) != 0) return discard(temp, errno);
  if (::close(fd.release()) != 0) return discard(temp, errno);
  if (::rename(temp.c_str(), path.c_str()) != 0) return discard(path, errno);
  // The rename is durable only once the folder's entry is on disk.
  Fd dir(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.get() < 0) return osError(folder.string(), errno);
  if (::fsync(dir.get()) != 0) return osError(folder.string(), errno);
  return {};
}

Result<void> makeFolders(const std::string& path) {
  return createFolders(path);
}

}  // namespace tandem::io
