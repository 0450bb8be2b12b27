// Fuzz target: what an import reads from a stick before any routine (SPEC §9, §12): the bundle
// manifest, the signature file, the key files and file names. Whatever decodes re-encodes to the
// same meaning; every refusal says why.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "bundle/keys.hpp"
#include "bundle/manifest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tandem::bundle;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto m = decodeManifest(text);
  if (m) {
    auto back = decodeManifest(encodeManifest(*m));
    if (!back || back->key != m->key || back->routines.size() != m->routines.size())
      __builtin_trap();
    for (std::size_t i = 0; i < m->routines.size(); ++i) {
      const ManifestEntry& a = m->routines[i];
      const ManifestEntry& b = back->routines[i];
      if (a.file != b.file || a.version != b.version || a.bytes != b.bytes ||
          a.sha256 != b.sha256 || fileNameProblem(a.file)) {
        __builtin_trap();
      }
    }
  } else if (m.error().message.empty()) {
    __builtin_trap();
  }
  if (auto s = decodeSignature(text); s && encodeSignature(*s).size() != 129) __builtin_trap();
  if (auto k = decodePublicKey(text)) {
    auto again = decodePublicKey(encodePublicKey(*k));
    if (!again || *again != *k) __builtin_trap();
  }
  if (auto k = decodeSecretKey(text)) {
    auto again = decodeSecretKey(encodeSecretKey(*k));
    if (!again || *again != *k) __builtin_trap();
  }
  if (auto p = fileNameProblem(text);
      !p && (text.find('/') != std::string_view::npos || text == ".." || text.starts_with('.'))) {
    __builtin_trap();
  }
  return 0;
}
