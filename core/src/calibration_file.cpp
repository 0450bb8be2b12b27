#include "core/calibration_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>


namespace tandem {
namespace {

constexpr std::string_view kMagic = "tandem-calibration 1";
constexpr float kMaxTranslationM = 10.0f;

std::unexpected<Error> bad(std::string m) {
  return fail(ErrorCode::BadInput, std::move(m));
}

void putFloat(std::string& out, float v) {
  char buf[32];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}
void putFloats(std::string& out, const float* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += ',';
    putFloat(out, v[i]);
  }
}
void putMat(std::string& out, const Mat3& m) {
  float v[9];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) v[3 * r + c] = m(r, c);
  }
  putFloats(out, v, 9);
}
void putVec(std::string& out, const Vec3& p) {
  const float v[3] = {p.x(), p.y(), p.z()};
  putFloats(out, v, 3);
}

bool printableToken(std::string_view s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s) {
    if (c <= ' ' || c > '~') return false;
  }
  return true;
}

std::string body(const StoredCalibration& c) {
  const Calibration& k = c.calibration;
  std::string s = std::string(kMagic) + "\n";
  s += "created: " + std::to_string(c.createdUnixSeconds) + "\n";
  s += "sensors: " + std::to_string(k.sensorCount) + "\n";
  for (std::size_t i = 0; i < k.sensorCount; ++i) {
    const SensorIdentity& id = c.sensors[i];
    // An empty identity (a sensor that reports none) is written "-".
    s += "sensor: " + std::to_string(i) + " serial=" + (id.serial.empty() ? "-" : id.serial) +
         " port=" + (id.port.empty() ? "-" : id.port) + " gravity=";
    if (id.gravity) {
      putVec(s, *id.gravity);
    } else {
      s += "none";
    }
    s += "\n";
  }
  for (std::size_t i = 0; i < k.sensorCount; ++i) {
    s += "transform: " + std::to_string(i) + " r=";
    putMat(s, k.sensorToMain[i].rotation);
    s += " t=";
    putVec(s, k.sensorToMain[i].translation);
    s += " residual-mm=";
    putFloat(s, k.residualMm[i]);
    s += " pairs=" + std::to_string(k.pairs[i]) + "\n";
  }
  s += "limbs:";
  for (float l : k.limbLengths) {
    s += ' ';
    putFloat(s, l);
  }
  s += "\nbody-frame: r=";
  putMat(s, k.bodyFrame.rotation);
  s += " origin=";
  putVec(s, k.bodyFrame.origin);
  s += "\n";
  return s;
}

std::string shaOf(std::string_view s, Sha256Hex sha256) {
  const std::span<const std::byte> part = std::as_bytes(std::span(s));
  return sha256(std::span(&part, 1));
}

// One line at a time, with its number for the messages.
struct Lines {
  std::string_view text;
  std::size_t pos = 0, number = 0;
  bool next(std::string_view& line) {
    if (pos >= text.size()) return false;
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) return false;  // every line ends with '\n'
    line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++number;
    return true;
  }
  std::unexpected<Error> error(const std::string& what) const {
    return bad("line " + std::to_string(number) + ": " + what);
  }
};

bool parseFloats(std::string_view s, float* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t end = i + 1 < n ? s.find(',') : s.size();
    if (end == std::string_view::npos) return false;
    auto r = std::from_chars(s.data(), s.data() + end, out[i]);
    if (r.ec != std::errc() || r.ptr != s.data() + end || !std::isfinite(out[i])) return false;
    s.remove_prefix(std::min(s.size(), end + 1));
    if (i + 1 < n && s.empty()) return false;
  }
  return true;
}

template <class T>
bool parseInt(std::string_view s, T& out) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// "key=value" as the next space-separated word.
bool word(std::string_view& rest, std::string_view key, std::string_view& value) {
  const std::size_t sp = rest.find(' ');
  const std::string_view w = rest.substr(0, sp);
  rest = sp == std::string_view::npos ? std::string_view() : rest.substr(sp + 1);
  if (w.size() <= key.size() || w.substr(0, key.size()) != key || w[key.size()] != '=')
    return false;
  value = w.substr(key.size() + 1);
  return true;
}

bool isRotation(const Mat3& r) {
  return (r.transpose() * r - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-3f &&
         std::fabs(r.determinant() - 1.0f) < 1e-3f;
}

Result<Mat3> parseRotation(std::string_view s) {
  float v[9];
  if (!parseFloats(s, v, 9)) return bad("a rotation needs 9 finite numbers");
  Mat3 m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = v[3 * r + c];
  }
  if (!isRotation(m)) return bad("not a rotation (not orthonormal with determinant 1)");
  return m;
}

Result<Vec3> parseVec(std::string_view s, float limit) {
  float v[3];
  if (!parseFloats(s, v, 3)) return bad("needs 3 finite numbers");
  const Vec3 p(v[0], v[1], v[2]);
  if (p.cwiseAbs().maxCoeff() > limit)
    return bad("beyond " + std::to_string(static_cast<int>(limit)) + " m");
  return p;
}

}  // namespace

std::string encodeCalibration(const StoredCalibration& c, Sha256Hex sha256) {
  std::string s = body(c);
  s += "sha256: " + shaOf(s, sha256) + "\n";
  return s;
}

Result<StoredCalibration> decodeCalibration(std::string_view text, Sha256Hex sha256) {
  if (text.size() > 16 * 1024) return bad("larger than a calibration can be");
  Lines in{text};
  std::string_view line;
  if (!in.next(line) || line != kMagic) {
    return bad("not a calibration file of this firmware (it does not start with '" +
               std::string(kMagic) + "')");
  }
  StoredCalibration c;
  Calibration& k = c.calibration;
  auto field = [&](std::string_view key, std::string_view& value) -> Result<void> {
    if (!in.next(line)) return bad("the file ends before '" + std::string(key) + ":'");
    if (!line.starts_with(key) || line.substr(key.size(), 2) != ": ") {
      return in.error("expected '" + std::string(key) + ":'");
    }
    value = line.substr(key.size() + 2);
    return {};
  };
  std::string_view v;
  if (auto r = field("created", v); !r) return std::unexpected(r.error());
  if (!parseInt(v, c.createdUnixSeconds)) return in.error("created must be a whole number");
  if (auto r = field("sensors", v); !r) return std::unexpected(r.error());
  if (!parseInt(v, k.sensorCount) || k.sensorCount < 1 || k.sensorCount > kMaxSensors) {
    return in.error("sensors must be 1 to " + std::to_string(kMaxSensors));
  }
  for (std::size_t i = 0; i < k.sensorCount; ++i) {
    if (auto r = field("sensor", v); !r) return std::unexpected(r.error());
    std::string_view rest = v, value;
    std::size_t index = 0;
    const std::size_t sp = rest.find(' ');
    if (sp == std::string_view::npos || !parseInt(rest.substr(0, sp), index) || index != i) {
      return in.error("sensor " + std::to_string(i) + " expected here");
    }
    rest.remove_prefix(sp + 1);
    SensorIdentity id;
    if (!word(rest, "serial", value) || !printableToken(value))
      return in.error("serial=... expected");
    id.serial = value == "-" ? std::string_view() : value;
    if (!word(rest, "port", value) || !printableToken(value)) return in.error("port=... expected");
    id.port = value == "-" ? std::string_view() : value;
    if (!word(rest, "gravity", value) || !rest.empty())
      return in.error("gravity=... expected last");
    if (value != "none") {
      auto g = parseVec(value, 20.0f);
      if (!g) return in.error("gravity: " + g.error().message);
      id.gravity = *g;
    }
    c.sensors.push_back(std::move(id));
  }
  for (std::size_t i = 0; i < k.sensorCount; ++i) {
    if (auto r = field("transform", v); !r) return std::unexpected(r.error());
    std::string_view rest = v, value;
    std::size_t index = 0;
    const std::size_t sp = rest.find(' ');
    if (sp == std::string_view::npos || !parseInt(rest.substr(0, sp), index) || index != i) {
      return in.error("transform " + std::to_string(i) + " expected here");
    }
    rest.remove_prefix(sp + 1);
    if (!word(rest, "r", value)) return in.error("r=... expected");
    auto rot = parseRotation(value);
    if (!rot) return in.error(rot.error().message);
    if (!word(rest, "t", value)) return in.error("t=... expected");
    auto t = parseVec(value, kMaxTranslationM);
    if (!t) return in.error("t: " + t.error().message);
    if (!word(rest, "residual-mm", value) || !parseFloats(value, &k.residualMm[i], 1) ||
        k.residualMm[i] < 0 || k.residualMm[i] > 1000) {
      return in.error("residual-mm=... (0 to 1000) expected");
    }
    if (!word(rest, "pairs", value) || !parseInt(value, k.pairs[i]) || !rest.empty()) {
      return in.error("pairs=... expected last");
    }
    k.sensorToMain[i] = RigidTransform{*rot, *t};
  }
  if (auto r = field("limbs", v); !r) return std::unexpected(r.error());
  {
    std::string joined(v);
    for (char& ch : joined) {
      if (ch == ' ') ch = ',';
    }
    if (!parseFloats(joined, k.limbLengths.data(), kJointCount)) {
      return in.error("limbs must be 20 finite lengths");
    }
    for (float l : k.limbLengths) {
      if (l < 0 || l > kMaxStoredLimbM) return in.error("a limb length outside 0 to 0.8 m");
    }
  }
  if (auto r = field("body-frame", v); !r) return std::unexpected(r.error());
  {
    std::string_view rest = v, value;
    if (!word(rest, "r", value)) return in.error("r=... expected");
    auto rot = parseRotation(value);
    if (!rot) return in.error(rot.error().message);
    if (!word(rest, "origin", value) || !rest.empty()) return in.error("origin=... expected last");
    auto o = parseVec(value, kMaxTranslationM);
    if (!o) return in.error("origin: " + o.error().message);
    k.bodyFrame = BodyFrame{*rot, *o};
  }
  const std::size_t hashed = in.pos;
  if (auto r = field("sha256", v); !r) return std::unexpected(r.error());
  if (v != shaOf(text.substr(0, hashed), sha256)) {
    return bad("checksum mismatch: the file is damaged or was changed after it was written");
  }
  if (in.pos != text.size()) return bad("text after the sha256 line");
  return c;
}

Result<void> stillValid(const StoredCalibration& stored, std::span<const SensorIdentity> now,
                        float maxTiltDeg) {
  if (now.size() != stored.sensors.size()) {
    return fail(ErrorCode::Refused, "calibrated for " + std::to_string(stored.sensors.size()) +
                                        " sensors, " + std::to_string(now.size()) + " attached");
  }
  for (std::size_t i = 0; i < now.size(); ++i) {
    const SensorIdentity& then = stored.sensors[i];
    const std::string which = "sensor " + std::to_string(i + 1);
    if (now[i].serial != then.serial) {
      return fail(ErrorCode::Refused, which + " is another one (serial " + now[i].serial +
                                          ", was " + then.serial + ")");
    }
    if (now[i].port != then.port) {
      return fail(ErrorCode::Refused, which + " was replugged into another port (" + now[i].port +
                                          ", was " + then.port + ")");
    }
    if (now[i].gravity && then.gravity && now[i].gravity->norm() > 1 && then.gravity->norm() > 1) {
      const float c = now[i].gravity->normalized().dot(then.gravity->normalized());
      const float deg = std::acos(std::clamp(c, -1.0f, 1.0f)) * 180.0f / std::numbers::pi_v<float>;
      if (deg > maxTiltDeg) {
        char buf[96];
        std::snprintf(buf, sizeof buf, " was moved (tilted by %.1f degrees, more than %.1f)",
                      static_cast<double>(deg), static_cast<double>(maxTiltDeg));
        return fail(ErrorCode::Refused, which + buf);
      }
    }
  }
  return {};
}

}  // namespace tandem
