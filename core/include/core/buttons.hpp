#pragma once
// The kiosk's buttons (SPEC §10): every input backend (GPIO lines, evdev keys, standard input)
// delivers timestamped edges of up to three buttons; ButtonLogic debounces them and turns them
// into short and long presses. With only a start button: a short press starts, a long press
// calibrates (the kiosk decides; this only classifies).
//
// Debouncing: a level counts only once it has held for `debounce` (contacts bounce for a few
// milliseconds; a glitch shorter than that is no press). A press is long once it has been held
// for `longPress`: the long press is reported while the button is still down (the person sees
// the box react without letting go), and its release then reports nothing. A release before that
// is a short press.
// Events come out in time order when the edges go in in time order.
// \context The frame loop owns a ButtonLogic: push() the edges a backend read, tick() once per
// loop iteration, pop() the events. No allocation, noexcept.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace tandem {

enum class Button : std::uint8_t { Start, Calibrate, Next };
inline constexpr std::size_t kButtonCount = 3;
const char* buttonName(Button b) noexcept;

// A change of a button's level, as a backend saw it (bounces included). Times in microseconds
// on CLOCK_MONOTONIC.
struct ButtonEdge {
  Button button = Button::Start;
  bool pressed = false;
  std::int64_t timeUs = 0;
};

enum class PressKind : std::uint8_t { Short, Long };

struct ButtonEvent {
  Button button = Button::Start;
  PressKind kind = PressKind::Short;
  std::int64_t timeUs = 0;  // when the press became short (its release) or long (its threshold)
};

struct ButtonTiming {
  std::int64_t debounceUs = 30'000;
  std::int64_t longPressUs = 1'500'000;
};

// Every backend: a descriptor for the loop's poll() (readable when edges wait), and a read that
// never blocks and never allocates.
class ButtonInput {
 public:
  virtual ~ButtonInput() = default;
  virtual int pollFd() const noexcept = 0;
  // Reads the edges that are ready into out; returns how many (0 when none).
  virtual std::size_t readEdges(std::span<ButtonEdge> out) noexcept = 0;
  // False once the device went away (unplugged keyboard); the loop may reopen it.
  virtual bool healthy() const noexcept { return true; }
};

class ButtonLogic {
 public:
  explicit ButtonLogic(ButtonTiming timing = {}) noexcept : timing_(timing) {}

  void push(const ButtonEdge& edge) noexcept;
  // Settles levels that have held for the debounce time and reports long presses due by nowUs.
  void tick(std::int64_t nowUs) noexcept;
  bool pop(ButtonEvent& out) noexcept;
  bool held(Button b) const noexcept { return state(b).stable; }
  std::uint64_t dropped() const noexcept { return dropped_; }  // events lost to a full queue

 private:
  struct State {
    bool raw = false;  // level of the last edge
    std::int64_t rawSince = 0;
    bool stable = false;  // debounced level
    std::int64_t pressedAt = 0;
    bool longReported = false;
  };
  State& state(Button b) noexcept { return states_[static_cast<std::size_t>(b)]; }
  const State& state(Button b) const noexcept { return states_[static_cast<std::size_t>(b)]; }
  void settle(Button b, std::int64_t nowUs) noexcept;
  void checkLong(Button b, std::int64_t nowUs) noexcept;
  void emit(Button b, PressKind k, std::int64_t t) noexcept;

  ButtonTiming timing_;
  std::array<State, kButtonCount> states_{};
  std::array<ButtonEvent, 16> queue_{};
  std::size_t head_ = 0, size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace tandem
