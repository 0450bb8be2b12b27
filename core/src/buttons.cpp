#include "core/buttons.hpp"

namespace tandem {

const char* buttonName(Button b) noexcept {
  switch (b) {
    case Button::Start:
      return "start";
    case Button::Calibrate:
      return "calibrate";
    case Button::Next:
      return "next";
  }
  return "?";
}

void ButtonLogic::emit(Button b, PressKind k, std::int64_t t) noexcept {
  if (size_ == queue_.size()) {
    ++dropped_;
    return;
  }
  queue_[(head_ + size_) % queue_.size()] = ButtonEvent{b, k, t};
  ++size_;
}

// The raw level became stable at rawSince + debounce: apply it as of that time.
void ButtonLogic::settle(Button b, std::int64_t nowUs) noexcept {
  State& s = state(b);
  if (s.raw == s.stable || nowUs - s.rawSince < timing_.debounceUs) return;
  s.stable = s.raw;
  if (s.stable) {
    s.pressedAt = s.rawSince;
    s.longReported = false;
    return;
  }
  // Released: short unless it was reported long (or is long by now: one tick may cover both).
  if (!s.longReported) {
    const bool isLong = s.rawSince - s.pressedAt >= timing_.longPressUs;
    emit(b, isLong ? PressKind::Long : PressKind::Short,
         isLong ? s.pressedAt + timing_.longPressUs : s.rawSince);
  }
}

// A held button becomes long at pressedAt + longPress; a release not yet settled (still within
// the debounce) ends the holding at its edge, unless it turns out to be a bounce.
void ButtonLogic::checkLong(Button b, std::int64_t nowUs) noexcept {
  State& s = state(b);
  const std::int64_t heldUntil = s.raw ? nowUs : s.rawSince;
  if (s.stable && !s.longReported && heldUntil - s.pressedAt >= timing_.longPressUs) {
    s.longReported = true;
    emit(b, PressKind::Long, s.pressedAt + timing_.longPressUs);
  }
}

void ButtonLogic::push(const ButtonEdge& e) noexcept {
  if (static_cast<std::size_t>(e.button) >= kButtonCount) return;
  // Everything due before this edge, on every button, is reported first: events come out in
  // time order when edges go in in time order.
  tick(e.timeUs);
  State& s = state(e.button);
  if (e.pressed != s.raw) {
    s.raw = e.pressed;
    s.rawSince = e.timeUs;
  }
}

void ButtonLogic::tick(std::int64_t nowUs) noexcept {
  for (std::size_t i = 0; i < kButtonCount; ++i) {
    const auto b = static_cast<Button>(i);
    settle(b, nowUs);
    checkLong(b, nowUs);
  }
}

bool ButtonLogic::pop(ButtonEvent& out) noexcept {
  if (size_ == 0) return false;
  out = queue_[head_];
  head_ = (head_ + 1) % queue_.size();
  --size_;
  return true;
}

}  // namespace tandem
