#include "bundle/bundle_import.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/atomic_file.hpp"
#include "io/sha256.hpp"

namespace tandem::bundle {
namespace {

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// What kind of entry st describes, as a refusal reason; empty for a regular file.
std::string kindProblem(const struct stat& st) {
  switch (st.st_mode & S_IFMT) {
    case S_IFREG:
      return {};
    case S_IFLNK:
      return "symlink (not followed)";
    case S_IFCHR:
    case S_IFBLK:
      return "device node";
    case S_IFIFO:
      return "FIFO";
    case S_IFSOCK:
      return "socket";
    case S_IFDIR:
      return "folder inside the bundle";
    default:
      return "not a regular file";
  }
}

// Reads a regular file of at most maxBytes from dir without following links or blocking on a
// FIFO; the fstat of the open descriptor decides, so a swap after the listing is caught.
Result<std::vector<std::byte>> readEntry(int dir, const std::string& name, std::uint64_t maxBytes,
                                         std::uint64_t* sizeOut = nullptr) {
  Fd f;
  f.fd = ::openat(dir, name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (f.fd < 0) {
    if (errno == ELOOP) return fail(ErrorCode::Refused, "symlink (not followed)");
    if (errno == ENOENT) return fail(ErrorCode::NotFound, "missing");
    return fail(ErrorCode::Io, std::string("cannot open: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) return fail(ErrorCode::Io, "cannot stat");
  if (auto k = kindProblem(st); !k.empty()) return fail(ErrorCode::Refused, k);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (sizeOut) *sizeOut = size;
  if (size > maxBytes) {
    return fail(ErrorCode::Refused, "oversized (" + std::to_string(size) + " bytes, at most " +
                                        std::to_string(maxBytes) + ")");
  }
  std::vector<std::byte> bytes(static_cast<std::size_t>(size) + 1);
  std::size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(f.fd, bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return fail(ErrorCode::Io, std::string("cannot read: ") + std::strerror(errno));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got != size) return fail(ErrorCode::Refused, "changed while being read");
  bytes.resize(got);
  return bytes;
}

std::string_view asText(const std::vector<std::byte>& b) {
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

}  // namespace

Result<std::uint32_t> installedVersion(const std::string& dir, const std::string& id,
                                       const ImportOptions& options) {
  const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (d < 0) return 0u;
  Fd df{d};
  auto bytes = readEntry(d, id + options.routineExtension,
                         options.maxRoutineBytes ? options.maxRoutineBytes : UINT64_MAX);
  if (!bytes) return 0u;
  auto facts = options.check(*bytes);
  if (!facts || facts->id != id) return 0u;
  return facts->version;
}

ImportReport importBundle(const std::string& stick, const ImportOptions& options) {
  ImportReport report;
  auto refuse = [&](std::string file, std::string reason) {
    report.refused.push_back({std::move(file), std::move(reason)});
    return report;
  };
  const std::uint64_t maxRoutine = options.maxRoutineBytes ? options.maxRoutineBytes : 64u << 20;

  // The stick's folders, never through a link.
  auto root = io::DirFd::open(stick);
  if (!root) return refuse(stick, root.error().message);
  auto tandem = io::DirFd::openAt(root->fd(), "tandem", stick + "/tandem");
  if (!tandem) return refuse("tandem", "no tandem folder on the stick, or not a plain folder");
  auto dir = io::DirFd::openAt(tandem->fd(), "routines", stick + "/tandem/routines");
  if (!dir) return refuse("tandem/routines", "no routines folder, or not a plain folder");

  // The listing: every entry's kind, before any is opened.
  std::vector<std::string> names;
  {
    const int fd = ::dup(dir->fd());
    DIR* d = fd >= 0 ? ::fdopendir(fd) : nullptr;
    if (!d) {
      if (fd >= 0) ::close(fd);
      return refuse("tandem/routines", "cannot list the folder");
    }
    while (const dirent* e = ::readdir(d)) {
      const std::string_view n = e->d_name;
      if (n == "." || n == "..") continue;
      if (names.size() == kMaxBundleRoutines + 2) {
        ::closedir(d);
        return refuse("tandem/routines",
                      "too many files (more than " + std::to_string(kMaxBundleRoutines + 2) + ")");
      }
      names.emplace_back(n);
    }
    ::closedir(d);
  }
  std::ranges::sort(names);
  for (const std::string& n : names) {
    struct stat st {};
    if (::fstatat(dir->fd(), n.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) {
      refuse(n, "cannot stat");
    } else if (auto k = kindProblem(st); !k.empty()) {
      refuse(n, k);
    } else if (auto p = fileNameProblem(n); p && n.front() != '.') {
      refuse(n, *p);
    }
  }
  // Hidden regular files (a laptop's ._name or .DS_Store) are not part of a bundle: never read.
  std::erase_if(names, [](const std::string& n) { return n.front() == '.'; });
  if (!report.ok()) return report;

  // Manifest and signature.
  auto manifestBytes = readEntry(dir->fd(), std::string(kManifestName), kMaxManifestBytes);
  if (!manifestBytes) {
    return refuse(std::string(kManifestName), manifestBytes.error().code == ErrorCode::NotFound
                                                  ? "missing manifest"
                                                  : manifestBytes.error().message);
  }
  auto sigBytes = readEntry(dir->fd(), std::string(kSignatureName), 1024);
  if (!sigBytes) {
    return refuse(std::string(kSignatureName), sigBytes.error().code == ErrorCode::NotFound
                                                   ? "missing signature"
                                                   : sigBytes.error().message);
  }
  auto manifest = decodeManifest(asText(*manifestBytes));
  if (!manifest) return refuse(std::string(kManifestName), manifest.error().message);
  auto sig = decodeSignature(asText(*sigBytes));
  if (!sig) return refuse(std::string(kSignatureName), sig.error().message);
  if (std::ranges::find(options.trustedKeys, manifest->key) == options.trustedKeys.end()) {
    return refuse(std::string(kSignatureName), "unknown key " + io::toHex(manifest->key).substr(0, 16) +
                                                   "... (not in import.trusted_keys)");
  }
  if (!verifyDetached(asText(*manifestBytes), *sig, manifest->key)) {
    return refuse(std::string(kSignatureName), "bad signature");
  }

  // Every listed routine, whole, before anything is written.
  struct Ready {
    std::string id;
    std::vector<std::byte> bytes;
  };
  std::vector<Ready> ready;
  std::map<std::string, std::string> idToFile;
  std::uint64_t total = 0;
  for (const ManifestEntry& e : manifest->routines) {
    if (std::ranges::find(names, e.file) == names.end()) {
      refuse(e.file, "missing (listed in the manifest)");
      continue;
    }
    if (e.bytes > maxRoutine) {
      refuse(e.file, "oversized (" + std::to_string(e.bytes) + " bytes, at most " +
                         std::to_string(maxRoutine) + ")");
      continue;
    }
    std::uint64_t actual = 0;
    auto bytes = readEntry(dir->fd(), e.file, maxRoutine, &actual);
    if (!bytes) {
      refuse(e.file, bytes.error().message);
      continue;
    }
    if (actual < e.bytes) {
      refuse(e.file,
             "truncated (" + std::to_string(actual) + " of " + std::to_string(e.bytes) + " bytes)");
      continue;
    }
    if (actual > e.bytes) {
      refuse(e.file, "larger than the manifest says (" + std::to_string(actual) + " bytes, " +
                         std::to_string(e.bytes) + " listed)");
      continue;
    }
    total += actual;
    if (total > kMaxBundleBytes) return refuse(e.file, "bundle too large");
    if (io::sha256(*bytes) != e.sha256) {
      refuse(e.file, "SHA-256 does not match the manifest");
      continue;
    }
    auto facts = options.check(*bytes);
    if (!facts) {
      refuse(e.file, "not a valid routine: " + facts.error().message);
      continue;
    }
    if (facts->version != e.version) {
      refuse(e.file, "routine version " + std::to_string(facts->version) +
                         " differs from the manifest's " + std::to_string(e.version));
      continue;
    }
    if (auto [it, fresh] = idToFile.emplace(facts->id, e.file); !fresh) {
      refuse(e.file, "routine id \"" + facts->id + "\" also in " + it->second);
      continue;
    }
    std::uint32_t installed = 0;
    for (const std::string& d : options.otherRoutineDirs) {
      installed = std::max(installed, installedVersion(d, facts->id, options).value_or(0));
    }
    installed =
        std::max(installed, installedVersion(options.routinesDir, facts->id, options).value_or(0));
    if (e.version < installed) {
      refuse(e.file, "downgrade: installed version " + std::to_string(installed) +
                         ", this bundle has " + std::to_string(e.version));
      continue;
    }
    ready.push_back({facts->id, std::move(*bytes)});
  }
  for (const std::string& n : names) {
    if (n == kManifestName || n == kSignatureName) continue;
    const bool listed = std::ranges::any_of(manifest->routines,
                                            [&](const ManifestEntry& e) { return e.file == n; });
    if (!listed) refuse(n, "not listed in the signed manifest");
  }
  if (!report.ok()) return report;

  // Install: each routine whole (temporary, fsync, rename, fsync the folder).
  (void)io::createFolders(options.routinesDir);  // a first import on a new box (synced)
  auto lib = io::DirFd::open(options.routinesDir);
  if (!lib) return refuse("routines", lib.error().message);
  io::removeStaleTemporaries(*lib);
  for (const Ready& r : ready) {
    if (auto w = io::writeFileAtomically(*lib, r.id + options.routineExtension, r.bytes); !w) {
      return refuse(r.id, "not installed: " + w.error().message);
    }
    report.installed.push_back(r.id);
  }
  return report;
}

}  // namespace tandem::bundle
