#include "store/export_status.hpp"

#include <charconv>

#include "io/atomic_file.hpp"

namespace tandem::store {

namespace {

constexpr std::string_view kMagic = "tandem-export-status 1";
constexpr std::string_view kOutcomes[] = {"sealed", "plaintext", "refused", "failed"};

// One line of at most kExportReasonMax bytes, cut at the last blank before it.
std::string oneLine(std::string_view text) {
  std::string out;
  for (char c : text) out.push_back(c == '\n' || c == '\r' || c == '\t' ? ' ' : c);
  if (out.size() > kExportReasonMax) {
    const auto blank = out.rfind(' ', kExportReasonMax - 3);
    out.resize(blank == std::string::npos || blank == 0 ? kExportReasonMax - 3 : blank);
    out += "...";
  }
  return out;
}

bool number(std::string_view v, std::size_t& out) {
  const auto r = std::from_chars(v.data(), v.data() + v.size(), out);
  return r.ec == std::errc{} && r.ptr == v.data() + v.size();
}

}  // namespace

std::string encodeExportStatus(const ExportStatus& s) {
  std::string t(kMagic);
  t += "\noutcome ";
  t += kOutcomes[static_cast<std::size_t>(s.outcome)];
  t += "\nreports " + std::to_string(s.reports);
  t += "\nsessions " + std::to_string(s.sessions);
  t += "\nreason " + oneLine(s.reason) + "\n";
  return t;
}

std::optional<ExportStatus> decodeExportStatus(std::string_view text) {
  ExportStatus s;
  bool magic = false, outcome = false;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    const std::string_view line = text.substr(0, nl);
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    if (!magic) {
      if (line != kMagic) return std::nullopt;
      magic = true;
      continue;
    }
    const auto sp = line.find(' ');
    const std::string_view key = line.substr(0, sp);
    const std::string_view value = sp == std::string_view::npos ? "" : line.substr(sp + 1);
    if (key == "outcome") {
      for (std::size_t i = 0; i < std::size(kOutcomes); ++i) {
        if (value == kOutcomes[i]) {
          s.outcome = static_cast<ExportOutcome>(i);
          outcome = true;
        }
      }
      if (!outcome) return std::nullopt;
    } else if (key == "reports") {
      if (!number(value, s.reports)) return std::nullopt;
    } else if (key == "sessions") {
      if (!number(value, s.sessions)) return std::nullopt;
    } else if (key == "reason") {
      s.reason = oneLine(value);
    }
  }
  if (!magic || !outcome) return std::nullopt;
  return s;
}

Result<void> writeExportStatus(const std::string& stateDir, const ExportStatus& s) {
  auto dir = io::DirFd::open(stateDir);
  if (!dir) return std::unexpected(dir.error());
  return io::writeFileAtomically(*dir, std::string(kExportStatusFile), encodeExportStatus(s));
}

}  // namespace tandem::store
