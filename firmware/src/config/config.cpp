// The configuration file: toml++ parses, this file checks every key and value and collects every
// problem with its line (config.hpp lists the keys).

#include "config/config.hpp"

#include <linux/input-event-codes.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <toml++/toml.h>

#include "core/calibration.hpp"
#include "core/routine_file.hpp"
#include "virtual_kinect/camera.hpp"

namespace tandem::config {
namespace {

struct KeyName {
  std::string_view name;
  int code;
};
// The keys a kiosk is likely to use, by their linux/input-event-codes.h names.
constexpr std::array kKeyNames = {
    KeyName{"KEY_ENTER", KEY_ENTER},
    KeyName{"KEY_KPENTER", KEY_KPENTER},
    KeyName{"KEY_SPACE", KEY_SPACE},
    KeyName{"KEY_C", KEY_C},
    KeyName{"KEY_N", KEY_N},
    KeyName{"KEY_S", KEY_S},
    KeyName{"KEY_RIGHT", KEY_RIGHT},
    KeyName{"KEY_LEFT", KEY_LEFT},
    KeyName{"KEY_UP", KEY_UP},
    KeyName{"KEY_DOWN", KEY_DOWN},
    KeyName{"KEY_PAGEUP", KEY_PAGEUP},
    KeyName{"KEY_PAGEDOWN", KEY_PAGEDOWN},
    KeyName{"KEY_F1", KEY_F1},
    KeyName{"KEY_F2", KEY_F2},
    KeyName{"KEY_F3", KEY_F3},
    KeyName{"KEY_1", KEY_1},
    KeyName{"KEY_2", KEY_2},
    KeyName{"KEY_3", KEY_3},
    KeyName{"KEY_PLAYPAUSE", KEY_PLAYPAUSE},
    KeyName{"KEY_NEXTSONG", KEY_NEXTSONG},
    KeyName{"BTN_0", BTN_0},
    KeyName{"BTN_1", BTN_1},
    KeyName{"BTN_2", BTN_2},
    KeyName{"BTN_LEFT", BTN_LEFT},
    KeyName{"BTN_RIGHT", BTN_RIGHT},
    KeyName{"BTN_TRIGGER", BTN_TRIGGER},
};

// Walks the parsed document, recording each problem as "SOURCE:LINE: KEY: reason".
class Checker {
 public:
  explicit Checker(std::string_view source) : source_(source) {}

  void problem(const toml::source_region& where, std::string_view key, std::string_view reason) {
    std::string line = source_;
    line += ':';
    line += std::to_string(where.begin.line);
    line += ": ";
    line += key;
    line += ": ";
    line += reason;
    problems_.push_back(std::move(line));
  }
  const std::vector<std::string>& problems() const { return problems_; }

  // Every key of t must be one of `known`.
  void onlyKeys(const toml::table& t, std::string_view prefix,
                std::initializer_list<std::string_view> known) {
    for (auto&& [k, v] : t) {
      if (std::find(known.begin(), known.end(), k.str()) == known.end()) {
        std::string list;
        for (std::string_view n : known) {
          if (!list.empty()) list += ", ";
          list += n;
        }
        problem(k.source(), join(prefix, k.str()), "unknown key (known here: " + list + ")");
      }
    }
  }

  // A sub-table, or nullptr when absent (a non-table is a problem).
  const toml::table* table(const toml::table& t, std::string_view key, std::string_view prefix) {
    const toml::node* n = t.get(key);
    if (n == nullptr) return nullptr;
    if (!n->is_table()) {
      problem(n->source(), join(prefix, key), "must be a table ([" + join(prefix, key) + "])");
      return nullptr;
    }
    return n->as_table();
  }

  void boolean(const toml::table& t, std::string_view key, std::string_view prefix, bool& out) {
    const toml::node* n = t.get(key);
    if (n == nullptr) return;
    if (auto v = n->value_exact<bool>()) {
      out = *v;
    } else {
      problem(n->source(), join(prefix, key), "must be true or false");
    }
  }

  template <class Int>
  void integer(const toml::table& t, std::string_view key, std::string_view prefix,
               std::int64_t min, std::int64_t max, Int& out) {
    const toml::node* n = t.get(key);
    if (n == nullptr) return;
    auto v = n->value_exact<std::int64_t>();
    if (!v) {
      problem(n->source(), join(prefix, key), "must be a whole number");
    } else if (*v < min || *v > max) {
      problem(n->source(), join(prefix, key),
              "must lie from " + std::to_string(min) + " to " + std::to_string(max) + ", not " +
                  std::to_string(*v));
    } else {
      out = static_cast<Int>(*v);
    }
  }

  void string(const toml::table& t, std::string_view key, std::string_view prefix,
              std::string& out) {
    const toml::node* n = t.get(key);
    if (n == nullptr) return;
    if (auto v = n->value_exact<std::string>()) {
      out = *v;
    } else {
      problem(n->source(), join(prefix, key), "must be a string");
    }
  }

  void absolutePath(const toml::table& t, std::string_view key, std::string_view prefix,
                    std::string& out, bool emptyAllowed) {
    const toml::node* n = t.get(key);
    std::string v = out;
    string(t, key, prefix, v);
    if (n == nullptr || !n->is_string()) return;
    if (v.empty() ? !emptyAllowed : v.front() != '/') {
      problem(n->source(), join(prefix, key),
              std::string("must be an absolute path") + (emptyAllowed ? " or empty" : "") +
                  ", not \"" + v + "\"");
      return;
    }
    out = v;
  }

  template <class E, std::size_t N>
  void choice(const toml::table& t, std::string_view key, std::string_view prefix,
              const std::array<std::pair<std::string_view, E>, N>& options, E& out) {
    const toml::node* n = t.get(key);
    if (n == nullptr) return;
    std::string list;
    for (auto& [name, value] : options) {
      if (!list.empty()) list += ", ";
      list += name;
    }
    auto v = n->value_exact<std::string>();
    if (!v) {
      problem(n->source(), join(prefix, key), "must be one of " + list);
      return;
    }
    for (auto& [name, value] : options) {
      if (*v == name) {
        out = value;
        return;
      }
    }
    problem(n->source(), join(prefix, key), "must be one of " + list + ", not \"" + *v + "\"");
  }

  // A key code: a number or a name of kKeyNames.
  void keyCode(const toml::table& t, std::string_view key, std::string_view prefix, int& out) {
    const toml::node* n = t.get(key);
    if (n == nullptr) return;
    if (auto name = n->value_exact<std::string>()) {
      for (const KeyName& k : kKeyNames) {
        if (k.name == *name) {
          out = k.code;
          return;
        }
      }
      problem(n->source(), join(prefix, key),
              "unknown key name \"" + *name + "\" (use its number from linux/input-event-codes.h)");
      return;
    }
    integer(t, key, prefix, 1, KEY_MAX, out);
  }

  static std::string join(std::string_view prefix, std::string_view key) {
    if (prefix.empty()) return std::string(key);
    return std::string(prefix) + "." + std::string(key);
  }

 private:
  std::string source_;
  std::vector<std::string> problems_;
};

constexpr std::array<std::pair<std::string_view, SensorKind>, 3> kSensorKinds = {
    {{"kinect", SensorKind::Kinect},
     {"virtual", SensorKind::Virtual},
     {"replay", SensorKind::Replay}}};
constexpr std::array<std::pair<std::string_view, ScreenKind>, 2> kScreenKinds = {
    {{"kms", ScreenKind::Kms}, {"offscreen", ScreenKind::Offscreen}}};
constexpr std::array<std::pair<std::string_view, ScreenView>, 2> kScreenViews = {
    {{"three-quarter", ScreenView::ThreeQuarter}, {"front", ScreenView::Front}}};
constexpr std::array<std::pair<std::string_view, Palette>, 2> kPalettes = {
    {{"normal", Palette::BlueToRed}, {"colour-blind", Palette::ColourBlindSafe}}};

void readSensors(Checker& c, const toml::table& root, Config& cfg) {
  const toml::node* n = root.get("sensors");
  if (n == nullptr) return;
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    c.problem(n->source(), "sensors", "must be an array of tables ([[sensors]])");
    return;
  }
  if (a->empty() || a->size() > kMaxSensors) {
    c.problem(n->source(), "sensors", "must list 1 to " + std::to_string(kMaxSensors) + " sensors");
    return;
  }
  cfg.sensors.clear();
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table& t = *a->at(i).as_table();
    const std::string prefix = "sensors[" + std::to_string(i) + "]";
    c.onlyKeys(t, prefix, {"kind", "serial", "placement", "path"});
    SensorConfig s;
    c.choice(t, "kind", prefix, kSensorKinds, s.kind);
    c.string(t, "serial", prefix, s.serial);
    c.string(t, "placement", prefix, s.placement);
    c.string(t, "path", prefix, s.path);
    const toml::source_region& where = t.source();
    auto misplaced = [&](std::string_view key, std::string_view kind) {
      if (const toml::node* m = t.get(key)) {
        c.problem(m->source(), prefix + "." + std::string(key),
                  "is not used by a sensor of kind " + std::string(kind));
      }
    };
    switch (s.kind) {
      case SensorKind::Kinect:
        misplaced("placement", "kinect");
        misplaced("path", "kinect");
        if (s.serial.size() > 64 ||
            s.serial.find_first_not_of(
                "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz") !=
                std::string::npos) {
          c.problem(
              t.get("serial")->source(), prefix + ".serial",
              "must be the Kinect's serial (letters and digits, as `tandem sensors` lists it)");
        }
        break;
      case SensorKind::Virtual:
        misplaced("serial", "virtual");
        misplaced("path", "virtual");
        if (s.placement.empty()) s.placement = i == 0 ? "front" : "left45";
        if (!virt::namedPlacement(s.placement)) {
          std::string names;
          for (std::string_view p : virt::placementNames())
            names += (names.empty() ? "" : ", ") + std::string(p);
          c.problem(t.get("placement") ? t.get("placement")->source() : where,
                    prefix + ".placement",
                    "unknown placement \"" + s.placement + "\" (known: " + names + ")");
        }
        break;
      case SensorKind::Replay:
        misplaced("serial", "replay");
        misplaced("placement", "replay");
        if (s.path.empty() || s.path.front() != '/') {
          c.problem(t.get("path") ? t.get("path")->source() : where, prefix + ".path",
                    "a replay sensor needs the absolute path of a recording");
        }
        break;
    }
    cfg.sensors.push_back(std::move(s));
  }
}

void readScreen(Checker& c, const toml::table& root, Config& cfg) {
  const toml::table* t = c.table(root, "screen", "");
  if (t == nullptr) return;
  c.onlyKeys(*t, "screen", {"kind", "width", "height", "out_dir", "every_nth", "view"});
  ScreenConfig& s = cfg.screen;
  c.choice(*t, "kind", "screen", kScreenKinds, s.kind);
  c.choice(*t, "view", "screen", kScreenViews, s.view);
  c.integer(*t, "width", "screen", 0, 7680, s.width);
  c.integer(*t, "height", "screen", 0, 4320, s.height);
  c.absolutePath(*t, "out_dir", "screen", s.outDir, true);
  c.integer(*t, "every_nth", "screen", 1, 1'000'000, s.everyNth);
  if ((s.width == 0) != (s.height == 0)) {
    c.problem(t->source(), "screen", "width and height go together (both 0: the screen's mode)");
  } else if (s.width != 0 && (s.width < 320 || s.height < 240)) {
    c.problem(t->source(), "screen", "the size must be at least 320x240");
  }
}

void readInputs(Checker& c, const toml::table& root, Config& cfg) {
  const toml::table* t = c.table(root, "inputs", "");
  if (t == nullptr) return;
  c.onlyKeys(*t, "inputs", {"gpio", "evdev", "stdin"});
  c.boolean(*t, "stdin", "inputs", cfg.inputs.stdinKeys);
  if (const toml::table* g = c.table(*t, "gpio", "inputs")) {
    const std::string p = "inputs.gpio";
    GpioConfig& gpio = cfg.inputs.gpio;
    c.onlyKeys(*g, p,
               {"enabled", "chip", "start", "calibrate", "next", "active_low", "debounce_ms",
                "long_press_ms"});
    c.boolean(*g, "enabled", p, gpio.enabled);
    c.string(*g, "chip", p, gpio.chip);
    c.integer(*g, "start", p, -1, 1023, gpio.startLine);
    c.integer(*g, "calibrate", p, -1, 1023, gpio.calibrateLine);
    c.integer(*g, "next", p, -1, 1023, gpio.nextLine);
    c.boolean(*g, "active_low", p, gpio.activeLow);
    c.integer(*g, "debounce_ms", p, 0, 500, gpio.debounceMs);
    c.integer(*g, "long_press_ms", p, 300, 10'000, gpio.longPressMs);
    if (gpio.chip.empty()) c.problem(g->source(), p + ".chip", "must name a GPIO chip");
    const std::array<std::pair<const char*, int>, 3> lines = {
        {{"start", gpio.startLine}, {"calibrate", gpio.calibrateLine}, {"next", gpio.nextLine}}};
    for (std::size_t i = 0; i < lines.size(); ++i) {
      for (std::size_t k = i + 1; k < lines.size(); ++k) {
        if (lines[i].second >= 0 && lines[i].second == lines[k].second) {
          c.problem(g->get(lines[k].first) ? g->get(lines[k].first)->source() : g->source(),
                    p + "." + lines[k].first,
                    "line " + std::to_string(lines[k].second) + " is already the " +
                        lines[i].first + " button");
        }
      }
    }
    if (gpio.enabled && gpio.startLine < 0) {
      c.problem(g->source(), p + ".start", "an enabled GPIO input needs the start button's line");
    }
    if (gpio.longPressMs <= gpio.debounceMs) {
      c.problem(g->source(), p + ".long_press_ms", "must be longer than debounce_ms");
    }
  }
  if (const toml::table* e = c.table(*t, "evdev", "inputs")) {
    const std::string p = "inputs.evdev";
    EvdevConfig& ev = cfg.inputs.evdev;
    c.onlyKeys(*e, p, {"device", "start_key", "calibrate_key", "next_key"});
    c.absolutePath(*e, "device", p, ev.device, true);
    c.keyCode(*e, "start_key", p, ev.startKey);
    c.keyCode(*e, "calibrate_key", p, ev.calibrateKey);
    c.keyCode(*e, "next_key", p, ev.nextKey);
    if (ev.startKey == ev.calibrateKey || ev.startKey == ev.nextKey ||
        ev.calibrateKey == ev.nextKey) {
      c.problem(e->source(), p, "start_key, calibrate_key and next_key must differ");
    }
  }
}

// A list of absolute public-key file paths.
void keyFiles(Checker& c, const toml::table& t, const std::string& table, const char* key,
              std::vector<std::string>& out) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return;
  const std::string name = table + "." + key;
  const toml::array* a = n->as_array();
  if (a == nullptr) {
    c.problem(n->source(), name, "must be a list of public-key file paths");
    return;
  }
  for (std::size_t k = 0; k < a->size(); ++k) {
    auto v = a->at(k).value_exact<std::string>();
    if (!v || v->empty() || v->front() != '/') {
      c.problem(a->at(k).source(), name + "[" + std::to_string(k) + "]",
                "must be the absolute path of a public-key file");
    } else {
      out.push_back(*v);
    }
  }
}

void readRest(Checker& c, const toml::table& root, Config& cfg) {
  if (const toml::table* g = c.table(root, "grading", "")) {
    c.onlyKeys(*g, "grading", {"window", "palette", "feedback"});
    c.integer(*g, "window", "grading", 0, static_cast<std::int64_t>(kMaxRoutineFrames),
              cfg.grading.window);
    c.choice(*g, "palette", "grading", kPalettes, cfg.grading.palette);
    c.boolean(*g, "feedback", "grading", cfg.grading.feedback);
  }
  if (const toml::table* sp = c.table(root, "speech", "")) {
    c.onlyKeys(*sp, "speech", {"volume", "mute", "device"});
    c.integer(*sp, "volume", "speech", 0, 100, cfg.speech.volume);
    c.boolean(*sp, "mute", "speech", cfg.speech.mute);
    c.string(*sp, "device", "speech", cfg.speech.device);
  }
  if (const toml::table* r = c.table(root, "realtime", "")) {
    c.onlyKeys(*r, "realtime", {"sched_fifo_priority", "mlockall"});
    c.integer(*r, "sched_fifo_priority", "realtime", 0, 99, cfg.realtime.schedFifoPriority);
    c.boolean(*r, "mlockall", "realtime", cfg.realtime.mlockall);
  }
  if (const toml::table* i = c.table(root, "import", "")) {
    c.onlyKeys(*i, "import", {"trusted_keys"});
    keyFiles(c, *i, "import", "trusted_keys", cfg.import.trustedKeys);
  }
  if (const toml::table* e = c.table(root, "export", "")) {
    c.onlyKeys(*e, "export", {"recipients", "plaintext"});
    keyFiles(c, *e, "export", "recipients", cfg.exports.recipients);
    c.boolean(*e, "plaintext", "export", cfg.exports.plaintext);
  }
  if (const toml::table* p = c.table(root, "paths", "")) {
    c.onlyKeys(*p, "paths", {"state_dir", "routines_dir"});
    c.absolutePath(*p, "state_dir", "paths", cfg.paths.stateDir, false);
    c.absolutePath(*p, "routines_dir", "paths", cfg.paths.routinesDir, false);
  }
}

}  // namespace

Result<Config> parseConfig(std::string_view text, std::string_view sourceName) {
  toml::table root;
  try {
    root = toml::parse(text, sourceName);
  } catch (const toml::parse_error& e) {
    return fail(ErrorCode::BadInput, std::string(sourceName) + ":" +
                                         std::to_string(e.source().begin.line) + ": " +
                                         std::string(e.description()));
  }
  Checker c(sourceName);
  c.onlyKeys(root, "",
             {"sensors", "screen", "inputs", "grading", "speech", "realtime", "import", "export",
              "paths"});
  Config cfg;
  readSensors(c, root, cfg);
  readScreen(c, root, cfg);
  readInputs(c, root, cfg);
  readRest(c, root, cfg);
  if (!c.problems().empty()) {
    std::string all;
    for (const std::string& p : c.problems()) all += (all.empty() ? "" : "\n") + p;
    return fail(ErrorCode::BadInput, std::move(all));
  }
  return cfg;
}

Result<Config> loadConfig(const std::string& path, bool explicitlyNamed) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) && !explicitlyNamed) return Config{};
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::NotFound, path + ": cannot be read");
  // A configuration is a few kilobytes; refuse anything that could not be one.
  constexpr std::size_t kMaxBytes = 1u << 20;
  std::string text(kMaxBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxBytes) return fail(ErrorCode::BadInput, path + ": larger than 1 MiB");
  return parseConfig(text, path);
}

const char* sensorKindName(SensorKind k) {
  for (auto& [name, value] : kSensorKinds) {
    if (value == k) return name.data();
  }
  return "?";
}

const char* screenKindName(ScreenKind k) {
  for (auto& [name, value] : kScreenKinds) {
    if (value == k) return name.data();
  }
  return "?";
}

}  // namespace tandem::config
