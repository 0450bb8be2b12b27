#pragma once
// What the kiosk machine's tests share: a press at a time, and a machine of two sensors and three
// routines with the next button, a 10-second routine and the default timings.

#include <gtest/gtest.h>

#include <cstdint>

#include "kiosk/kiosk_machine.hpp"

namespace tandem::test {

inline constexpr std::int64_t kS = 1'000'000;

inline kiosk::ButtonEvent press(std::int64_t t, kiosk::Button b = kiosk::Button::Start,
                                kiosk::Press p = kiosk::Press::Short) {
  return {b, p, t};
}

class MachineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    m.configure(t, 2, 3, true);
    m.setRoutineLength(10 * kS);
  }
  kiosk::Timings t;
  kiosk::KioskMachine m;
};

}  // namespace tandem::test
