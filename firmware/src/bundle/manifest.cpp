#include "bundle/manifest.hpp"

#include <charconv>

#include "io/sha256.hpp"

namespace tandem::bundle {
namespace {

constexpr std::string_view kMagic = "tandem-bundle 1";

template <class T>
bool parseUnsigned(std::string_view s, T& out) {
  if (s.empty() || s.size() > 20 || s[0] == '+' || (s.size() > 1 && s[0] == '0')) return false;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size() && out.size() < 8) {
    const std::size_t end = s.find(' ', i);
    out.push_back(s.substr(i, end == std::string_view::npos ? s.size() - i : end - i));
    if (end == std::string_view::npos) break;
    i = end + 1;
  }
  return out;
}

}  // namespace

std::optional<std::string> fileNameProblem(std::string_view name) {
  if (name.empty()) return "empty name";
  if (name.find('/') != std::string_view::npos || name.find('\\') != std::string_view::npos ||
      name == "." || name == "..") {
    return "path traversal in name";
  }
  if (name.front() == '.') return "hidden name";
  if (name.size() > kMaxFileNameBytes) return "name too long";
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u >= 0x7f) return "name not printable";
  }
  return std::nullopt;
}

std::string encodeManifest(const Manifest& m) {
  std::string s = std::string(kMagic) + "\nkey: " + io::toHex(m.key) + "\n";
  for (const ManifestEntry& e : m.routines) {
    s += "routine: " + e.file + " " + std::to_string(e.version) + " " + std::to_string(e.bytes) +
         " " + io::toHex(e.sha256) + "\n";
  }
  return s + "end\n";
}

Result<Manifest> decodeManifest(std::string_view text) {
  auto bad = [](std::size_t line, std::string why) {
    return fail(ErrorCode::BadInput, "manifest line " + std::to_string(line) + ": " + why);
  };
  if (text.size() > kMaxManifestBytes) {
    return fail(ErrorCode::BadInput,
                "manifest larger than " + std::to_string(kMaxManifestBytes) + " bytes");
  }
  Manifest m;
  bool haveKey = false, ended = false;
  std::size_t pos = 0, line = 0;
  while (pos < text.size()) {
    ++line;
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) return bad(line, "no line break at the end");
    const std::string_view l = text.substr(pos, nl - pos);
    pos = nl + 1;
    for (char c : l) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u >= 0x7f) return bad(line, "holds a control or non-ASCII character");
    }
    if (ended) return bad(line, "text after \"end\"");
    if (line == 1) {
      if (l != kMagic)
        return bad(line, "not a tandem bundle manifest (expected \"tandem-bundle 1\")");
      continue;
    }
    if (l == "end") {
      ended = true;
      continue;
    }
    if (l.starts_with("key: ")) {
      if (haveKey) return bad(line, "a second key");
      if (!io::fromHex(l.substr(5), m.key)) return bad(line, "key is not 64 hex digits");
      haveKey = true;
      continue;
    }
    if (l.starts_with("routine: ")) {
      const auto w = words(l.substr(9));
      if (w.size() != 4) return bad(line, "routine needs: file version bytes sha256");
      ManifestEntry e;
      e.file = std::string(w[0]);
      if (auto p = fileNameProblem(e.file)) return bad(line, *p + " \"" + e.file + "\"");
      if (!parseUnsigned(w[1], e.version) || e.version == 0) {
        return bad(line, "version is not a whole number >= 1");
      }
      if (!parseUnsigned(w[2], e.bytes)) return bad(line, "bytes is not a whole number");
      if (!io::fromHex(w[3], e.sha256)) return bad(line, "sha256 is not 64 hex digits");
      for (const ManifestEntry& o : m.routines) {
        if (o.file == e.file) return bad(line, "\"" + e.file + "\" listed twice");
      }
      if (m.routines.size() == kMaxBundleRoutines) {
        return bad(line, "more than " + std::to_string(kMaxBundleRoutines) + " routines");
      }
      m.routines.push_back(std::move(e));
      continue;
    }
    return bad(line, "unknown line \"" + std::string(l.substr(0, 40)) + "\"");
  }
  if (line == 0) return fail(ErrorCode::BadInput, "manifest is empty");
  if (!haveKey) return fail(ErrorCode::BadInput, "manifest names no key");
  if (!ended) return fail(ErrorCode::BadInput, "manifest is truncated (no \"end\" line)");
  if (m.routines.empty()) return fail(ErrorCode::BadInput, "manifest lists no routine");
  return m;
}

std::string encodeSignature(const SignatureBytes& s) {
  return io::toHex(s) + "\n";
}

Result<SignatureBytes> decodeSignature(std::string_view text) {
  SignatureBytes s{};
  if (text.size() != 129 || text.back() != '\n' || !io::fromHex(text.substr(0, 128), s)) {
    return fail(ErrorCode::BadInput, "bad signature (not 128 hex digits and a line break)");
  }
  return s;
}

}  // namespace tandem::bundle
