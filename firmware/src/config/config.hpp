#pragma once
// The box's configuration (SPEC §10): one TOML file, /etc/tandem/tandem.toml by default. Every key
// is optional; the defaults below are the kiosk's (two Kinects, one start button on GPIO). Unknown
// keys and wrong values are errors naming the file, line and key (`tandem config check FILE`).
//
//   [[sensors]]                 one table per sensor, the first is the main sensor
//   kind = "kinect"             kinect | virtual | replay
//   serial = "A00366A08819..."  kinect: this serial (empty: the next one found)
//   placement = "front"         virtual: a placement name of `tandem simulate --list`
//   path = "/media/rec/front"   replay: a `tandem simulate` folder or a skeleton file
//
//   [screen]  kind = "kms" | "offscreen", width, height (0: the screen's mode), out_dir,
//             every_nth (offscreen: write every Nth frame as PNG),
//             view = "three-quarter" | "front" (the session's skeletons: in perspective from a
//             three-quarter angle, or flat from straight in front)
//   [inputs.gpio]  enabled, chip, start, calibrate, next (line offsets; -1: none), active_low,
//                  debounce_ms, long_press_ms
//   [inputs.evdev] device (path; "" off), start_key, calibrate_key, next_key (linux/input.h
//                  codes, as numbers or names such as "KEY_ENTER")
//   [inputs]  stdin = false     development: keys s, c, n on standard input (capital: long)
//   [grading] window (expert frames; 0: full width), palette = "normal" | "colour-blind",
//             feedback = true (false: the paper's control condition, no colours)
//   [speech]  volume (0-100, percent of the voice's full amplitude), mute = false, device
//             (an ALSA PCM name, "default"): the session's cues spoken; no such device: shown only
//   [realtime] sched_fifo_priority (0: off, 1..99), mlockall
//   [import]  trusted_keys = ["/etc/tandem/keys/tech.pub", ...]
//   [paths]   state_dir, routines_dir (the shipped library)

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/colour_map.hpp"
#include "core/result.hpp"

namespace tandem::config {

inline constexpr const char* kDefaultConfigPath = "/etc/tandem/tandem.toml";
inline constexpr const char* kDefaultStateDir = "/var/lib/tandem";
inline constexpr const char* kDefaultRoutinesDir = "/usr/share/tandem/routines";

enum class SensorKind : std::uint8_t { Kinect, Virtual, Replay };

struct SensorConfig {
  SensorKind kind = SensorKind::Kinect;
  std::string serial;     // kinect
  std::string placement;  // virtual
  std::string path;       // replay
};

enum class ScreenKind : std::uint8_t { Kms, Offscreen };

enum class ScreenView : std::uint8_t { ThreeQuarter, Front };

struct ScreenConfig {
  ScreenKind kind = ScreenKind::Kms;
  ScreenView view = ScreenView::ThreeQuarter;
  int width = 0;       // 0: the attached screen's preferred mode (kms), 1280 (offscreen)
  int height = 0;      // 0: as above, 720 (offscreen)
  std::string outDir;  // offscreen: where PNGs go ("" : none written)
  int everyNth = 30;   // offscreen: one PNG every Nth frame
};

struct GpioConfig {
  bool enabled = true;
  std::string chip = "gpiochip0";  // name, path (/dev/gpiochip0) or label
  // Line offsets on the chip; -1: no such button. The default start line is BCM 17, pin 11 of
  // the Raspberry Pi header, next to a ground pin (a common wiring for one arcade button).
  int startLine = 17;
  int calibrateLine = -1;
  int nextLine = -1;
  bool activeLow = true;   // the button pulls the line to ground against a pull-up
  int debounceMs = 30;     // contact bounce of arcade buttons settles within ~5-20 ms
  int longPressMs = 1500;  // long enough not to happen by accident, short enough for a senior
};

struct EvdevConfig {
  std::string device;     // e.g. /dev/input/by-id/usb-...-event-kbd; "" : off
  int startKey = 28;      // KEY_ENTER (a big USB button usually sends Enter or Space)
  int calibrateKey = 46;  // KEY_C
  int nextKey = 49;       // KEY_N
};

struct InputsConfig {
  GpioConfig gpio;
  EvdevConfig evdev;
  bool stdinKeys = false;
};

struct GradingConfig {
  std::size_t window = 0;  // 0: full-width DTW
  Palette palette = Palette::BlueToRed;
  bool feedback = true;
};

struct SpeechConfig {
  int volume = 100;  // the mixer sets the loudness of the box's speaker; this scales the voice
  bool mute = false;
  std::string device = "default";
};

struct RealtimeConfig {
  int schedFifoPriority = 0;  // 0: normal scheduling
  bool mlockall = false;
};

struct ImportConfig {
  std::vector<std::string> trustedKeys;  // public-key files (Ed25519) for routine bundles
};

// Session reports leave the box only sealed (SPEC §8): `tandem export` seals each report to
// every recipient's public key (the clinic's, made with `tandem keygen`); with none it refuses,
// and writes plaintext only when plaintext = true says so.
struct ExportConfig {
  std::vector<std::string> recipients;  // public-key files (tandem keygen --public)
  bool plaintext = false;
};

struct PathsConfig {
  std::string stateDir = kDefaultStateDir;
  std::string routinesDir = kDefaultRoutinesDir;
};

struct Config {
  std::vector<SensorConfig> sensors = {SensorConfig{}, SensorConfig{}};
  ScreenConfig screen;
  InputsConfig inputs;
  GradingConfig grading;
  SpeechConfig speech;
  RealtimeConfig realtime;
  ImportConfig import;
  ExportConfig exports;
  PathsConfig paths;
};

// Parses and validates TOML text. On failure the message lists every problem found, one a line,
// each as "NAME:LINE: KEY: reason" (NAME is sourceName, e.g. the file's path).
Result<Config> parseConfig(std::string_view toml, std::string_view sourceName);

// Reads the file. A missing file at the default path gives the defaults (a kiosk with no
// configuration file works); a missing file named explicitly is an error.
Result<Config> loadConfig(const std::string& path, bool explicitlyNamed);

const char* sensorKindName(SensorKind k);
const char* screenKindName(ScreenKind k);

}  // namespace tandem::config
