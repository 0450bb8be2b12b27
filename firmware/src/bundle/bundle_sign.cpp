#include "bundle/bundle_sign.hpp"

#include <filesystem>
#include <set>

#include "io/atomic_file.hpp"
#include "io/sha256.hpp"

namespace tandem::bundle {

Result<SignedBundle> signBundle(const SecretKeyBytes& secret,
                                const std::vector<std::string>& routinePaths,
                                const std::string& outDir, const RoutineCheck& check,
                                std::uint64_t maxRoutineBytes) {
  if (routinePaths.empty()) return fail(ErrorCode::InvalidArgument, "no routine to sign");
  if (routinePaths.size() > kMaxBundleRoutines) {
    return fail(ErrorCode::InvalidArgument,
                "at most " + std::to_string(kMaxBundleRoutines) + " routines in one bundle");
  }
  SignedBundle out;
  out.manifest.key = publicKeyOf(secret);
  std::vector<std::string> contents;
  std::set<std::string> ids;
  for (const std::string& path : routinePaths) {
    const std::string name = std::filesystem::path(path).filename().string();
    if (auto p = fileNameProblem(name)) return fail(ErrorCode::InvalidArgument, path + ": " + *p);
    auto text = io::readWholeFile(path, maxRoutineBytes);
    if (!text) return std::unexpected(text.error());
    const auto bytes = std::as_bytes(std::span(text->data(), text->size()));
    auto facts = check(bytes);
    if (!facts) return fail(ErrorCode::BadInput, path + ": " + facts.error().message);
    if (!ids.insert(facts->id).second) {
      return fail(ErrorCode::InvalidArgument, path + ": routine id \"" + facts->id + "\" twice");
    }
    for (const ManifestEntry& e : out.manifest.routines) {
      if (e.file == name) return fail(ErrorCode::InvalidArgument, path + ": file name twice");
    }
    out.manifest.routines.push_back({name, facts->version, text->size(), io::sha256(bytes)});
    contents.push_back(std::move(*text));
  }
  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  auto dir = io::DirFd::open(outDir);
  if (!dir) return std::unexpected(dir.error());
  for (std::size_t i = 0; i < contents.size(); ++i) {
    const std::string& name = out.manifest.routines[i].file;
    if (auto w = io::writeFileAtomically(*dir, name, contents[i]); !w) {
      return std::unexpected(w.error());
    }
    out.files.push_back(name);
  }
  const std::string manifest = encodeManifest(out.manifest);
  if (auto w = io::writeFileAtomically(*dir, std::string(kManifestName), manifest); !w) {
    return std::unexpected(w.error());
  }
  const std::string sig = encodeSignature(signDetached(manifest, secret));
  if (auto w = io::writeFileAtomically(*dir, std::string(kSignatureName), sig); !w) {
    return std::unexpected(w.error());
  }
  if (auto s = io::syncFileSystem(*dir); !s) return std::unexpected(s.error());
  return out;
}

}  // namespace tandem::bundle
