// The routine file codec (routine_file.hpp has the format and the checks).

#include "core/routine_file.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <string_view>

#include "core/base/statistics.hpp"

namespace tandem {
namespace {

constexpr std::string_view kMagic = "tandem-routine";
constexpr std::string_view kFrameLayout = "i64le-time-us 20x(f32le-x f32le-y f32le-z u8-state)";
constexpr std::size_t kMaxHeaderLine = 8 * 1024;

std::string str(std::size_t v) {
  return std::to_string(v);
}

// --- encoding --------------------------------------------------------------------------------

std::string escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out;
}

void appendFloat(std::string& out, float v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  out.append(buf, r.ptr);
}

// The oldest format that says everything (format 1's bytes, and so its hash, as before format 2).
std::uint32_t formatOf(const Routine& r) {
  if (!r.trackerLiveFloor.empty()) return 4;
  if (r.trackerFloor) return 3;
  return r.cues.empty() && r.moreTakes.empty() ? kOldestRoutineFormatVersion : 2;
}

void appendFloats(std::string& out, std::span<const float> values) {
  for (float v : values) {
    out += ' ';
    appendFloat(out, v);
  }
}

// "left upper arm" is written "left-upper-arm".
std::string cueLimbName(std::size_t limb) {
  std::string n(limbName(std::min(limb, kLimbCount - 1)));
  std::replace(n.begin(), n.end(), ' ', '-');
  return n;
}

std::optional<std::size_t> cueLimbByName(std::string_view name) {
  for (std::size_t l = 0; l < kLimbCount; ++l)
    if (cueLimbName(l) == name) return l;
  return std::nullopt;
}

// Everything the checksum covers: the header lines before `sha256:`.
std::string headerText(const Routine& r) {
  std::string h;
  h += std::string(kMagic) + " " + std::to_string(formatOf(r)) + "\n";
  h += "id: " + r.id + "\n";
  h += "version: " + std::to_string(r.version) + "\n";
  h += "name: " + r.name + "\n";
  h += "description: " + escape(r.description) + "\n";
  h += "author: " + r.author + "\n";
  h += "recorded: " + r.recorded + "\n";
  h += "nu:";
  appendFloats(h, r.nu);
  h += "\n";
  for (const RoutineStep& s : r.steps) {
    h += "step: " + std::to_string(s.firstFrame) + " " + std::to_string(s.lastFrame) + " " +
         s.caption + "\n";
  }
  for (const RoutineCue& c : r.cues) {
    h += "cue: " + cueLimbName(c.limb) + " " + std::string(coaching::cueKindName(c.kind)) + " " +
         c.text + "\n";
  }
  h += "frames: " + str(r.frames.size()) + "\n";
  if (formatOf(r) > kOldestRoutineFormatVersion) {  // format 2: the further takes, maybe none
    h += "more-takes:";
    for (const std::vector<Skeleton>& take : r.moreTakes) h += " " + str(take.size());
    h += "\n";
  }
  if (r.trackerFloor) {
    h += "tracker-floor:";
    appendFloats(h, *r.trackerFloor);
    h += "\n";
  }
  if (!r.trackerLiveFloor.empty())
    h += "tracker-live-floor: " + str(r.trackerLiveFloor.size()) + "\n";
  h += "frame-layout: " + std::string(kFrameLayout) + "\n";
  return h;
}

void putLe(std::vector<std::byte>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::byte>(v >> (8 * i)));
}

std::vector<std::byte> frameData(const Routine& r) {
  std::vector<std::byte> out;
  std::size_t frames = 0;
  for (std::size_t k = 0; k < r.takes(); ++k) frames += r.take(k).size();
  out.reserve(frames * kRoutineFrameBytes + r.trackerLiveFloor.size() * kRoutineLiveFloorBytes);
  for (std::size_t k = 0; k < r.takes(); ++k) {
    for (const Skeleton& s : r.take(k)) {
      putLe(out, static_cast<std::uint64_t>(s.timestampUs), 8);
      for (std::size_t j = 0; j < kJointCount; ++j) {
        for (int a = 0; a < 3; ++a) putLe(out, std::bit_cast<std::uint32_t>(s.position[j][a]), 4);
        out.push_back(static_cast<std::byte>(s.state[j]));
      }
    }
  }
  for (const JointCosts& row : r.trackerLiveFloor)
    for (float v : row) putLe(out, std::bit_cast<std::uint32_t>(v), 4);
  return out;
}

std::string hashOf(std::string_view header, std::span<const std::byte> frames, Sha256Hex sha256) {
  const std::span<const std::byte> parts[] = {std::as_bytes(std::span(header)), frames};
  return sha256(std::span(parts));
}

// --- validation ------------------------------------------------------------------------------

std::unexpected<Error> bad(std::string message) {
  return fail(ErrorCode::BadInput, std::move(message));
}

// Valid UTF-8 without control characters (a line break only where allowed).
bool printableUtf8(std::string_view s, bool allowNewline) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if ((c < 0x20 && !(allowNewline && c == '\n')) || c == 0x7f) return false;
      ++i;
      continue;
    }
    const std::size_t n = c >= 0xf0 ? 3 : c >= 0xe0 ? 2 : c >= 0xc2 ? 1 : 0;
    if (n == 0 || c > 0xf4 || i + n >= s.size()) return false;
    std::uint32_t cp = c & (0x3fu >> n);
    for (std::size_t k = 1; k <= n; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3fu);
    }
    // Overlong forms, surrogates and beyond U+10FFFF.
    if ((n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) || cp > 0x10ffff ||
        (cp >= 0xd800 && cp <= 0xdfff)) {
      return false;
    }
    i += n + 1;
  }
  return true;
}

Result<void> checkText(std::string_view what, std::string_view s, std::size_t maxLen, bool required,
                       bool allowNewline = false) {
  if (required && s.empty()) return bad(std::string(what) + " is empty");
  if (s.size() > maxLen) {
    return bad(std::string(what) + " has " + str(s.size()) + " bytes, more than the " +
               str(maxLen) + " allowed");
  }
  if (!printableUtf8(s, allowNewline)) {
    return bad(std::string(what) + " is not printable UTF-8 (control characters or bad bytes)");
  }
  if (!s.empty() && (s.front() == ' ' || s.back() == ' ')) {
    return bad(std::string(what) + " starts or ends with a space");
  }
  return {};
}

Result<void> checkId(std::string_view id) {
  if (id.empty() || id.size() > kMaxRoutineIdLength) {
    return bad("id must have 1 to " + str(kMaxRoutineIdLength) + " characters");
  }
  for (char c : id) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-')) {
      return bad("id '" + std::string(id) + "' may hold only a-z, 0-9 and '-'");
    }
  }
  if (id.front() == '-') return bad("id must not start with '-'");
  return {};
}

Result<void> checkDate(std::string_view d) {
  auto digits = [&](std::size_t at, std::size_t n, int& v) {
    v = 0;
    for (std::size_t i = at; i < at + n; ++i) {
      if (d[i] < '0' || d[i] > '9') return false;
      v = v * 10 + (d[i] - '0');
    }
    return true;
  };
  int y = 0, m = 0, day = 0;
  if (d.size() != 10 || d[4] != '-' || d[7] != '-' || !digits(0, 4, y) || !digits(5, 2, m) ||
      !digits(8, 2, day)) {
    return bad("recorded date '" + std::string(d) + "' is not YYYY-MM-DD");
  }
  static constexpr std::array<int, 12> kDays = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (y < 1970 || m < 1 || m > 12 || day < 1 || day > kDays[static_cast<std::size_t>(m - 1)]) {
    return bad("recorded date '" + std::string(d) + "' is not a date");
  }
  return {};
}

Result<void> checkSensitivity(const Sensitivity& nu) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (!std::isfinite(nu[j]) || nu[j] <= 0 || nu[j] > kMaxSensitivity) {
      return bad("nu of " + std::string(jointName(j)) + " must be finite, above 0 and at most " +
                 str(static_cast<std::size_t>(kMaxSensitivity)));
    }
  }
  return {};
}

Result<void> checkTrackerFloor(const std::optional<JointCosts>& floor) {
  if (!floor) return {};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const float v = (*floor)[j];
    if (!std::isfinite(v) || v < 0 || v > kMaxTrackerFloor) {
      return bad("tracker-floor of " + std::string(jointName(j)) + " must be finite, from 0 to " +
                 str(static_cast<std::size_t>(kMaxTrackerFloor)));
    }
  }
  return {};
}

Result<void> checkTrackerLiveFloor(const Routine& r) {
  if (r.trackerLiveFloor.empty()) return {};
  if (!r.trackerFloor) return bad("a tracker-live-floor needs the tracker-floor");
  if (r.trackerLiveFloor.size() != r.frames.size()) {
    return bad("tracker-live-floor has " + str(r.trackerLiveFloor.size()) +
               " frames, the first take " + str(r.frames.size()));
  }
  for (std::size_t k = 0; k < r.trackerLiveFloor.size(); ++k) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const float v = r.trackerLiveFloor[k][j];
      if (!std::isfinite(v) || v < 0 || v > kMaxTrackerFloor) {
        return bad("tracker-live-floor frame " + str(k) + ": " + std::string(jointName(j)) +
                   " must be finite, from 0 to " + str(static_cast<std::size_t>(kMaxTrackerFloor)));
      }
    }
  }
  return {};
}

Result<void> checkSteps(const std::vector<RoutineStep>& steps, std::size_t frames) {
  if (steps.size() > kMaxRoutineSteps) {
    return bad(str(steps.size()) + " steps, more than the " + str(kMaxRoutineSteps) + " allowed");
  }
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const RoutineStep& s = steps[k];
    const std::string which = "step " + str(k + 1);
    if (s.firstFrame > s.lastFrame) return bad(which + " ends before it starts");
    if (s.lastFrame >= frames) {
      return bad(which + " ends at frame " + str(s.lastFrame) + ", past the last frame " +
                 str(frames - 1));
    }
    if (k > 0 && s.firstFrame <= steps[k - 1].lastFrame) {
      return bad(which + " overlaps or precedes step " + str(k));
    }
    if (auto r = checkText(which + " caption", s.caption, kMaxRoutineCaptionLength, true); !r) {
      return r;
    }
  }
  return {};
}

Result<void> checkCues(const std::vector<RoutineCue>& cues) {
  if (cues.size() > kMaxRoutineCues) {
    return bad(str(cues.size()) + " cues, more than the " + str(kMaxRoutineCues) + " allowed");
  }
  for (std::size_t k = 0; k < cues.size(); ++k) {
    const RoutineCue& c = cues[k];
    const std::string which = "cue " + str(k + 1);
    if (c.limb >= kLimbCount) return bad(which + ": no such limb");
    if (coaching::cueKindName(c.kind).empty()) return bad(which + ": not a kind of error");
    for (std::size_t i = 0; i < k; ++i) {
      if (cues[i].limb == c.limb && cues[i].kind == c.kind)
        return bad(which + " repeats cue " + str(i + 1) + "'s limb and kind");
    }
    if (auto r = checkText(which, c.text, kMaxRoutineCueLength, true); !r) return r;
  }
  return {};
}

// One take's frames; take: 0 for the first (messages "frame K: "), else "take T frame K: ".
Result<void> checkFrames(const std::vector<Skeleton>& frames, std::size_t take = 0) {
  const std::string ofTake = take == 0 ? "" : "take " + str(take + 1) + ": ";
  if (frames.size() < kMinRoutineFrames || frames.size() > kMaxRoutineFrames) {
    return bad(ofTake + str(frames.size()) + " frames; a " + (take == 0 ? "routine" : "take") +
               " has " + str(kMinRoutineFrames) + " to " + str(kMaxRoutineFrames));
  }
  std::array<std::vector<float>, kLimbCount> lengths;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Skeleton& s = frames[k];
    const std::string where =
        (take == 0 ? "" : "take " + str(take + 1) + " ") + "frame " + str(k) + ": ";
    if (k == 0 && s.timestampUs < 0) return bad(where + "negative time");
    if (k > 0) {
      const std::int64_t gap = s.timestampUs - frames[k - 1].timestampUs;
      if (gap <= 0) return bad(where + "time does not increase");
      if (gap > kMaxRoutineGapUs)
        return bad(where + "gap of " + str(static_cast<std::size_t>(gap)) + " us, over 1 s");
    }
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const auto st = static_cast<std::uint8_t>(s.state[j]);
      if (st > static_cast<std::uint8_t>(TrackingState::Tracked)) {
        return bad(where + std::string(jointName(j)) + ": unknown tracking state " + str(st));
      }
      for (int a = 0; a < 3; ++a) {
        const float v = s.position[j][a];
        if (!std::isfinite(v))
          return bad(where + std::string(jointName(j)) + ": not a finite number");
        if (std::fabs(v) > kMaxRoutineCoordinateM) {
          return bad(where + std::string(jointName(j)) + ": more than " +
                     str(static_cast<std::size_t>(kMaxRoutineCoordinateM)) + " m from the hips");
        }
      }
    }
    for (std::size_t limb = 0; limb < kLimbCount; ++limb) {
      const std::size_t c = limbChild(limb), p = limbParent(limb);
      if (s.state[c] == TrackingState::NotTracked || s.state[p] == TrackingState::NotTracked) {
        continue;
      }
      const float len = (s.position[c] - s.position[p]).norm();
      if (len > kMaxLimbFrameM) {
        return bad(where + "the " + std::string(limbName(limb)) + " is " +
                   std::to_string(len).substr(0, 4) + " m long, not a human limb");
      }
      lengths[limb].push_back(len);
    }
  }
  for (std::size_t limb = 0; limb < kLimbCount; ++limb) {
    auto& v = lengths[limb];
    if (v.empty()) continue;
    const float mid = median(v);
    if (mid < kMinLimbMedianM || mid > kMaxLimbMedianM) {
      return bad(ofTake + "the " + std::string(limbName(limb)) + " is " +
                 std::to_string(mid).substr(0, 5) +
                 " m long (median over the frames), outside the plausible 0.02 to 0.80 m");
    }
  }
  return {};
}

Result<void> checkTakes(const Routine& r) {
  if (r.takes() > kMaxRoutineTakes) {
    return bad(str(r.takes()) + " takes, more than the " + str(kMaxRoutineTakes) + " allowed");
  }
  for (std::size_t k = 0; k < r.takes(); ++k)
    if (auto c = checkFrames(r.take(k), k); !c) return c;
  return {};
}

// --- decoding --------------------------------------------------------------------------------

std::uint64_t getLe(const std::byte* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<std::uint64_t>(p[i]);
  return v;
}

template <class T>
bool parseWhole(std::string_view s, T& out) {
  if (s.empty() || s.front() == '+' || s.front() == ' ') return false;
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

class HeaderReader {
 public:
  explicit HeaderReader(std::string_view text) : text_(text) {}

  // The next line, without its '\n'; false at the end of the header text.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
    line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }
  std::size_t offset() const { return pos_; }
  Result<void> error(const std::string& what) const {
    return bad("line " + str(number_) + ": " + what);
  }
  // "key: value" with this key.
  Result<std::string_view> field(std::string_view key) {
    std::string_view line;
    if (!next(line))
      return std::unexpected(bad("the header ends before '" + std::string(key) + ":'").error());
    return valueOf(line, key);
  }
  Result<std::string_view> valueOf(std::string_view line, std::string_view key) const {
    if (line.size() < key.size() + 1 || line.substr(0, key.size()) != key ||
        line[key.size()] != ':') {
      return std::unexpected(error("expected '" + std::string(key) + ":', found '" +
                                   std::string(line.substr(0, 40)) + "'")
                                 .error());
    }
    std::string_view v = line.substr(key.size() + 1);
    if (!v.empty()) {
      if (v.front() != ' ')
        return std::unexpected(error("a space must follow '" + std::string(key) + ":'").error());
      v.remove_prefix(1);
    }
    return v;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

Result<std::string> unescape(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\') {
      out += s[i];
      continue;
    }
    if (i + 1 == s.size())
      return std::unexpected(Error{ErrorCode::BadInput, "a lone '\\' at the end"});
    const char e = s[++i];
    if (e == 'n') {
      out += '\n';
    } else if (e == '\\') {
      out += '\\';
    } else {
      return std::unexpected(
          Error{ErrorCode::BadInput, std::string("unknown escape '\\") + e + "'"});
    }
  }
  return out;
}

// One number per joint, separated by single spaces (nu, tracker-floor).
Result<void> parseJointNumbers(const HeaderReader& h, std::string_view key, std::string_view text,
                               std::array<float, kJointCount>& out) {
  std::size_t j = 0, pos = 0;
  while (pos <= text.size() && j <= kJointCount) {
    const std::size_t end = std::min(text.find(' ', pos), text.size());
    if (j == kJointCount) {
      j = kJointCount + 1;
      break;
    }
    if (!parseWhole(text.substr(pos, end - pos), out[j])) {
      return h.error(std::string(key) + ": '" + std::string(text.substr(pos, end - pos)) +
                     "' is not a number");
    }
    ++j;
    pos = end + 1;
  }
  if (j != kJointCount) return h.error(std::string(key) + " must have 20 numbers, one per joint");
  return {};
}

// Fails with the line number of the field in the header.
#define TANDEM_TRY_FIELD(var, reader, key)               \
  auto var##_r = (reader).field(key);                    \
  if (!var##_r) return std::unexpected(var##_r.error()); \
  const std::string_view var = *var##_r

// frameCounts: per take.
// liveFloorFrames: the rows of the tracker's live floor after the takes (format 4), else 0.
Result<Routine> decodeHeader(std::string_view text, std::vector<std::size_t>& frameCounts,
                             std::size_t& liveFloorFrames, std::string& sha,
                             std::size_t& hashedEnd) {
  HeaderReader h(text);
  Routine r;
  std::string_view line;
  h.next(line);
  if (line.substr(0, kMagic.size() + 1) != std::string(kMagic) + " ") {
    return std::unexpected(
        bad("not a routine file (it does not start with 'tandem-routine')").error());
  }
  if (!parseWhole(line.substr(kMagic.size() + 1), r.formatVersion)) {
    return std::unexpected(h.error("the format version is not a number").error());
  }
  if (r.formatVersion < kOldestRoutineFormatVersion || r.formatVersion > kRoutineFormatVersion) {
    return std::unexpected(bad("routine format " + std::to_string(r.formatVersion) +
                               " is not one this firmware reads (it reads formats " +
                               std::to_string(kOldestRoutineFormatVersion) + " to " +
                               std::to_string(kRoutineFormatVersion) + ")")
                               .error());
  }
  auto fieldCheck = [&](const Result<void>& c) -> Result<void> {
    if (!c) return h.error(c.error().message);
    return {};
  };
  TANDEM_TRY_FIELD(id, h, "id");
  if (auto c = fieldCheck(checkId(id)); !c) return std::unexpected(c.error());
  r.id = id;
  TANDEM_TRY_FIELD(version, h, "version");
  if (!parseWhole(version, r.version) || r.version == 0) {
    return std::unexpected(h.error("version must be a whole number from 1").error());
  }
  TANDEM_TRY_FIELD(name, h, "name");
  if (auto c = fieldCheck(checkText("name", name, kMaxRoutineNameLength, true)); !c)
    return std::unexpected(c.error());
  r.name = name;
  TANDEM_TRY_FIELD(description, h, "description");
  auto desc = unescape(description);
  if (!desc) return std::unexpected(h.error("description: " + desc.error().message).error());
  if (auto c =
          fieldCheck(checkText("description", *desc, kMaxRoutineDescriptionLength, false, true));
      !c) {
    return std::unexpected(c.error());
  }
  r.description = std::move(*desc);
  TANDEM_TRY_FIELD(author, h, "author");
  if (auto c = fieldCheck(checkText("author", author, kMaxRoutineAuthorLength, false)); !c)
    return std::unexpected(c.error());
  r.author = author;
  TANDEM_TRY_FIELD(recorded, h, "recorded");
  if (auto c = fieldCheck(checkDate(recorded)); !c) return std::unexpected(c.error());
  r.recorded = recorded;
  TANDEM_TRY_FIELD(nu, h, "nu");
  if (auto c = parseJointNumbers(h, "nu", nu, r.nu); !c) return std::unexpected(c.error());
  if (auto c = fieldCheck(checkSensitivity(r.nu)); !c) return std::unexpected(c.error());
  // Steps, then frames.
  for (;;) {
    if (!h.next(line)) return std::unexpected(bad("the header ends before 'frames:'").error());
    if (line.starts_with("step:")) {
      if (r.steps.size() == kMaxRoutineSteps) {
        return std::unexpected(h.error("more than " + str(kMaxRoutineSteps) + " steps").error());
      }
      auto v = h.valueOf(line, "step");
      if (!v) return std::unexpected(v.error());
      const std::size_t a = v->find(' ');
      const std::size_t b = a == std::string_view::npos ? a : v->find(' ', a + 1);
      RoutineStep s;
      if (b == std::string_view::npos || !parseWhole(v->substr(0, a), s.firstFrame) ||
          !parseWhole(v->substr(a + 1, b - a - 1), s.lastFrame)) {
        return std::unexpected(h.error("step must read 'step: FIRST LAST caption'").error());
      }
      s.caption = v->substr(b + 1);
      r.steps.push_back(std::move(s));
      continue;
    }
    if (line.starts_with("cue:") && r.formatVersion >= 2) {
      if (r.cues.size() == kMaxRoutineCues) {
        return std::unexpected(h.error("more than " + str(kMaxRoutineCues) + " cues").error());
      }
      auto v = h.valueOf(line, "cue");
      if (!v) return std::unexpected(v.error());
      const std::size_t a = v->find(' ');
      const std::size_t b = a == std::string_view::npos ? a : v->find(' ', a + 1);
      const auto limb = a == std::string_view::npos ? std::nullopt : cueLimbByName(v->substr(0, a));
      const coaching::CueKind kind = b == std::string_view::npos
                                         ? coaching::CueKind::None
                                         : coaching::cueKindByName(v->substr(a + 1, b - a - 1));
      if (!limb || kind == coaching::CueKind::None) {
        return std::unexpected(
            h.error("cue must read 'cue: LIMB KIND words' (e.g. 'cue: left-upper-arm forward "
                    "Tuck your elbow in')")
                .error());
      }
      r.cues.push_back({*limb, kind, std::string(v->substr(b + 1))});
      if (auto c = checkCues(r.cues); !c) return std::unexpected(h.error(c.error().message).error());
      continue;
    }
    auto v = h.valueOf(line, "frames");
    if (!v) return std::unexpected(v.error());
    std::size_t frameCount = 0;
    if (!parseWhole(*v, frameCount) || frameCount < kMinRoutineFrames ||
        frameCount > kMaxRoutineFrames) {
      return std::unexpected(h.error("frames must be a whole number from " +
                                     str(kMinRoutineFrames) + " to " + str(kMaxRoutineFrames))
                                 .error());
    }
    frameCounts.assign(1, frameCount);
    break;
  }
  if (auto c = checkSteps(r.steps, frameCounts.front()); !c) return std::unexpected(c.error());
  if (r.formatVersion > kOldestRoutineFormatVersion) {
    TANDEM_TRY_FIELD(more, h, "more-takes");
    for (std::size_t pos = 0; !more.empty() && pos <= more.size();) {
      const std::size_t end = std::min(more.find(' ', pos), more.size());
      std::size_t n = 0;
      if (frameCounts.size() == kMaxRoutineTakes) {
        return std::unexpected(
            h.error("more than " + str(kMaxRoutineTakes) + " takes in all").error());
      }
      if (!parseWhole(more.substr(pos, end - pos), n) || n < kMinRoutineFrames ||
          n > kMaxRoutineFrames) {
        return std::unexpected(h.error("more-takes: each take has a whole number of frames from " +
                                       str(kMinRoutineFrames) + " to " + str(kMaxRoutineFrames))
                                   .error());
      }
      frameCounts.push_back(n);
      pos = end + 1;
    }
  }
  if (r.formatVersion >= 3) {
    TANDEM_TRY_FIELD(floor, h, "tracker-floor");
    JointCosts f{};
    if (auto c = parseJointNumbers(h, "tracker-floor", floor, f); !c)
      return std::unexpected(c.error());
    r.trackerFloor = f;
    if (auto c = fieldCheck(checkTrackerFloor(r.trackerFloor)); !c)
      return std::unexpected(c.error());
  }
  liveFloorFrames = 0;
  if (r.formatVersion >= 4) {
    TANDEM_TRY_FIELD(live, h, "tracker-live-floor");
    if (!parseWhole(live, liveFloorFrames) || liveFloorFrames != frameCounts.front()) {
      return std::unexpected(h.error("tracker-live-floor must be the first take's frame count, " +
                                     str(frameCounts.front()))
                                 .error());
    }
  }
  TANDEM_TRY_FIELD(layout, h, "frame-layout");
  if (layout != kFrameLayout) {
    return std::unexpected(
        h.error("unknown frame layout '" + std::string(layout.substr(0, 80)) + "'").error());
  }
  hashedEnd = h.offset();
  TANDEM_TRY_FIELD(shaLine, h, "sha256");
  if (shaLine.size() != 64 ||
      shaLine.find_first_not_of("0123456789abcdef") != std::string_view::npos) {
    return std::unexpected(h.error("sha256 must be 64 lower-case hex digits").error());
  }
  sha = shaLine;
  if (!h.next(line) || line != "end") {
    return std::unexpected(h.error("expected 'end' after the sha256 line").error());
  }
  return r;
}

#undef TANDEM_TRY_FIELD

}  // namespace

Result<void> validateRoutine(const Routine& r) {
  if (r.formatVersion < kOldestRoutineFormatVersion || r.formatVersion > kRoutineFormatVersion)
    return bad("unknown format version");
  if (auto c = checkCues(r.cues); !c) return c;
  if (r.version == 0) return bad("version must be from 1");
  if (auto c = checkId(r.id); !c) return c;
  if (auto c = checkText("name", r.name, kMaxRoutineNameLength, true); !c) return c;
  if (auto c = checkText("description", r.description, kMaxRoutineDescriptionLength, false, true);
      !c)
    return c;
  if (auto c = checkText("author", r.author, kMaxRoutineAuthorLength, false); !c) return c;
  if (auto c = checkDate(r.recorded); !c) return c;
  if (auto c = checkSensitivity(r.nu); !c) return c;
  if (auto c = checkTrackerFloor(r.trackerFloor); !c) return c;
  if (auto c = checkTakes(r); !c) return c;
  if (auto c = checkTrackerLiveFloor(r); !c) return c;
  return checkSteps(r.steps, r.frames.size());
}

std::vector<std::byte> encodeRoutine(const Routine& routine, Sha256Hex sha256) {
  const std::string header = headerText(routine);
  const std::vector<std::byte> frames = frameData(routine);
  const std::string tail = "sha256: " + hashOf(header, frames, sha256) + "\nend\n";
  std::vector<std::byte> out;
  out.reserve(header.size() + tail.size() + frames.size());
  for (char c : header) out.push_back(static_cast<std::byte>(c));
  for (char c : tail) out.push_back(static_cast<std::byte>(c));
  out.insert(out.end(), frames.begin(), frames.end());
  return out;
}

std::string contentHash(const Routine& routine, Sha256Hex sha256) {
  return hashOf(headerText(routine), frameData(routine), sha256);
}

Result<Routine> decodeRoutine(std::span<const std::byte> bytes, Sha256Hex sha256) {
  if (bytes.size() > kMaxRoutineFileBytes) {
    return bad("the file has " + str(bytes.size()) + " bytes, more than a routine can (" +
               str(kMaxRoutineFileBytes) + ")");
  }
  // The header: text up to and including the line "end".
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()),
                             std::min(bytes.size(), kMaxRoutineHeaderBytes));
  std::size_t endAt = std::string_view::npos;
  for (std::size_t pos = 0, line = 1; pos < all.size(); ++line) {
    const std::size_t nl = all.find('\n', pos);
    if (nl == std::string_view::npos) break;
    if (nl - pos > kMaxHeaderLine) {
      return bad("line " + str(line) + ": longer than " + str(kMaxHeaderLine) + " bytes");
    }
    if (all.substr(pos, nl - pos) == "end") {
      endAt = nl + 1;
      break;
    }
    pos = nl + 1;
  }
  if (endAt == std::string_view::npos) {
    if (!all.starts_with(kMagic)) {
      return bad("not a routine file (it does not start with 'tandem-routine')");
    }
    return bad("the header has no 'end' line within its first " + str(kMaxRoutineHeaderBytes) +
               " bytes (truncated?)");
  }
  const std::string_view header = all.substr(0, endAt);
  std::vector<std::size_t> frameCounts;
  std::size_t liveFloorFrames = 0;
  std::string sha;
  std::size_t hashedEnd = 0;
  auto decoded = decodeHeader(header, frameCounts, liveFloorFrames, sha, hashedEnd);
  if (!decoded) return std::unexpected(decoded.error());
  Routine r = std::move(*decoded);

  const std::span<const std::byte> data = bytes.subspan(endAt);
  std::size_t frameCount = 0;
  for (std::size_t n : frameCounts) frameCount += n;
  const std::size_t expected =
      frameCount * kRoutineFrameBytes + liveFloorFrames * kRoutineLiveFloorBytes;
  if (data.size() < expected) {
    return bad("truncated: " + str(data.size()) + " bytes of frame data, " + str(frameCount) +
               " frames" + (liveFloorFrames > 0 ? " and the live floor" : "") + " need " +
               str(expected));
  }
  if (data.size() > expected) {
    return bad(str(data.size() - expected) + " bytes after the last frame");
  }
  // The checksum covers the header lines before "sha256:" and the frame data.
  if (hashOf(header.substr(0, hashedEnd), data, sha256) != sha) {
    return bad("checksum mismatch: the file is damaged or was changed after it was written");
  }
  r.moreTakes.resize(frameCounts.size() - 1);
  const std::byte* p = data.data();
  for (std::size_t k = 0; k < frameCounts.size(); ++k) {
    std::vector<Skeleton>& take = k == 0 ? r.frames : r.moreTakes[k - 1];
    take.resize(frameCounts[k]);
    for (Skeleton& s : take) {
      s.timestampUs = static_cast<std::int64_t>(getLe(p, 8));
      p += 8;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        for (int a = 0; a < 3; ++a, p += 4) {
          s.position[j][a] = std::bit_cast<float>(static_cast<std::uint32_t>(getLe(p, 4)));
        }
        s.state[j] = static_cast<TrackingState>(*p++);
      }
    }
  }
  r.trackerLiveFloor.resize(liveFloorFrames);
  for (JointCosts& row : r.trackerLiveFloor)
    for (float& v : row) v = std::bit_cast<float>(static_cast<std::uint32_t>(getLe(p, 4))), p += 4;
  if (auto c = checkTakes(r); !c) return std::unexpected(c.error());
  if (auto c = checkTrackerLiveFloor(r); !c) return std::unexpected(c.error());
  return r;
}

}  // namespace tandem
