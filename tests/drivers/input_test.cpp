// The button backends through the ButtonInput interface into core's ButtonLogic: standard input
// and evdev on pipes (the same code that reads a terminal or /dev/input/eventN), and GPIO's
// refusal when the chip does not exist.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <linux/input.h>
#include <poll.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "input/button_inputs.hpp"

namespace tandem::input {
namespace {

struct Pipe {
  int r = -1, w = -1;
  Pipe() {
    int fds[2];
    EXPECT_EQ(::pipe2(fds, O_CLOEXEC | O_NONBLOCK), 0);
    r = fds[0];
    w = fds[1];
  }
  ~Pipe() {
    if (r >= 0) ::close(r);
    if (w >= 0) ::close(w);
  }
  void put(const void* p, std::size_t n) { ASSERT_EQ(::write(w, p, n), static_cast<ssize_t>(n)); }
};

bool readable(int fd) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 0) == 1;
}

std::vector<ButtonEvent> through(ButtonInput& in, ButtonLogic& logic, std::int64_t tickUs) {
  std::array<ButtonEdge, 32> edges;
  const std::size_t n = in.readEdges(edges);
  for (std::size_t i = 0; i < n; ++i) logic.push(edges[i]);
  logic.tick(tickUs);
  std::vector<ButtonEvent> out;
  ButtonEvent e;
  while (logic.pop(e)) out.push_back(e);
  return out;
}

TEST(StdinButtons, KeysBecomeShortAndLongPresses) {
  Pipe p;
  const ButtonTiming timing{30'000, 1'500'000};
  auto in = stdinButtons(p.r, timing);  // borrows the descriptor, as it borrows fd 0
  EXPECT_FALSE(readable(in->pollFd()));
  p.put("s\nN x", 5);
  EXPECT_TRUE(readable(in->pollFd()));
  ButtonLogic logic(timing);
  const auto ev = through(*in, logic, monotonicNowUs() + 2'000'000);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].button, Button::Start);
  EXPECT_EQ(ev[0].kind, PressKind::Short);
  EXPECT_EQ(ev[1].button, Button::Next);
  EXPECT_EQ(ev[1].kind, PressKind::Long);
  EXPECT_FALSE(readable(in->pollFd()));
  EXPECT_EQ(in->readEdges(std::span<ButtonEdge>()), 0u);
}

input_event key(int code, int value, std::int64_t us) {
  input_event e{};
  e.input_event_sec = static_cast<decltype(e.input_event_sec)>(us / 1'000'000);
  e.input_event_usec = static_cast<decltype(e.input_event_usec)>(us % 1'000'000);
  e.type = EV_KEY;
  e.code = static_cast<std::uint16_t>(code);
  e.value = value;
  return e;
}

TEST(EvdevButtons, KeyEventsBecomePressesAndAutorepeatIsIgnored) {
  Pipe p;
  auto in = evdevButtonsOnFd(p.r, {{Button::Start, KEY_ENTER}, {Button::Calibrate, KEY_C}});
  p.r = -1;
  input_event syn{};
  syn.type = EV_SYN;
  const std::array<input_event, 8> events = {key(KEY_ENTER, 1, 1'000'000),
                                             syn,
                                             key(KEY_ENTER, 2, 1'250'000),  // autorepeat
                                             key(KEY_A, 1, 1'100'000),      // not bound
                                             key(KEY_ENTER, 0, 1'300'000),
                                             key(KEY_C, 1, 2'000'000),
                                             syn,
                                             key(KEY_C, 0, 4'000'000)};
  // Written in two uneven pieces: a reader must not lose an event split across reads.
  const auto* bytes = reinterpret_cast<const char*>(events.data());
  p.put(bytes, 100);
  ButtonLogic logic({30'000, 1'500'000});
  auto ev = through(*in, logic, 1'000'000);
  EXPECT_TRUE(ev.empty());
  p.put(bytes + 100, sizeof events - 100);
  ev = through(*in, logic, 5'000'000);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].button, Button::Start);
  EXPECT_EQ(ev[0].kind, PressKind::Short);
  EXPECT_EQ(ev[0].timeUs, 1'300'000);
  EXPECT_EQ(ev[1].button, Button::Calibrate);
  EXPECT_EQ(ev[1].kind, PressKind::Long);
  EXPECT_EQ(ev[1].timeUs, 3'500'000);
  EXPECT_TRUE(in->healthy());
}

TEST(EvdevButtons, ReadingAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  Pipe p;
  auto in = evdevButtonsOnFd(p.r, {{Button::Start, KEY_ENTER}});
  p.r = -1;
  ButtonLogic logic;
  std::array<ButtonEdge, 16> edges;
  std::size_t allocations = 0;
  for (int k = 0; k < 100; ++k) {
    const auto press = key(KEY_ENTER, k % 2, 1'000'000 + k * 100'000);
    p.put(&press, sizeof press);
    test::AllocationCounter count;
    const std::size_t n = in->readEdges(edges);
    for (std::size_t i = 0; i < n; ++i) logic.push(edges[i]);
    logic.tick(1'000'000 + k * 100'000);
    ButtonEvent e;
    while (logic.pop(e)) {
    }
    allocations += count.count();
  }
  EXPECT_EQ(allocations, 0u);
}

// Unplugged (here: the writer of a pipe gone, POLLHUP and end of file as an unplugged device's
// descriptor gives), the input leaves the poll set instead of making poll() return at once
// forever, says it is not healthy, and is opened again off the loop once it is back.
TEST(EvdevButtons, AnUnpluggedDeviceLeavesThePollSetAndIsOpenedAgainWhenItIsBack) {
  Pipe first, second;
  std::atomic<bool> back{false};
  std::atomic<int> tries{0};
  auto in = evdevButtonsOnFd(
      first.r, {{Button::Start, KEY_ENTER}},
      [&] {
        ++tries;
        if (!back.load()) return -1;
        const int fd = second.r;
        second.r = -1;
        return fd;
      },
      std::chrono::milliseconds(10));
  first.r = -1;
  std::array<ButtonEdge, 16> edges;
  const auto press = key(KEY_ENTER, 1, 1'000'000);
  first.put(&press, sizeof press);
  EXPECT_EQ(in->readEdges(edges), 1u);
  ASSERT_TRUE(in->healthy());

  ::close(first.w);  // unplugged
  first.w = -1;
  EXPECT_EQ(in->readEdges(edges), 0u);
  EXPECT_FALSE(in->healthy());
  EXPECT_EQ(in->pollFd(), -1) << "a hung-up descriptor left in the poll set spins the loop";
  for (int k = 0; k < 200 && tries.load() < 3; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_GE(tries.load(), 3) << "not retried while gone";
  EXPECT_EQ(in->readEdges(edges), 0u);
  EXPECT_FALSE(in->healthy());

  back = true;  // plugged in again
  for (int k = 0; k < 400 && !in->healthy(); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    (void)in->readEdges(edges);
  }
  ASSERT_TRUE(in->healthy());
  EXPECT_GE(in->pollFd(), 0);
  const auto again = key(KEY_ENTER, 0, 2'000'000);
  second.put(&again, sizeof again);
  ASSERT_EQ(in->readEdges(edges), 1u);
  EXPECT_FALSE(edges[0].pressed);
}

TEST(EvdevButtons, AMissingDeviceIsRefusedWithItsPath) {
  auto in = openEvdevButtons({"/dev/input/no-such-event", {{Button::Start, KEY_ENTER}}, true});
  ASSERT_FALSE(in);
  EXPECT_EQ(in.error().code, ErrorCode::NotFound);
  EXPECT_NE(in.error().message.find("/dev/input/no-such-event"), std::string::npos);
}

TEST(EvdevButtons, AFileThatIsNotAnInputDeviceIsRefused) {
  auto in = openEvdevButtons({"/dev/null", {{Button::Start, KEY_ENTER}}, true});
  ASSERT_FALSE(in);
  EXPECT_NE(in.error().message.find("not an evdev input device"), std::string::npos);
}

TEST(GpioButtons, AMissingChipFailsWithAClearMessage) {
  auto in = openGpioButtons({"tandem-no-such-chip", {{Button::Start, 17}}, true, "tandem-test"});
  ASSERT_FALSE(in);
  EXPECT_EQ(in.error().code, ErrorCode::NotFound);
  EXPECT_NE(in.error().message.find("GPIO chip 'tandem-no-such-chip' not found"), std::string::npos)
      << in.error().message;
  // It says what is there instead (here, typically: no chip at all).
  EXPECT_TRUE(in.error().message.find("present: gpiochip") != std::string::npos ||
              in.error().message.find("no GPIO chip exists here") != std::string::npos)
      << in.error().message;
}

TEST(GpioButtons, NoLinesIsAnError) {
  auto in = openGpioButtons({"gpiochip0", {}, true, "tandem-test"});
  ASSERT_FALSE(in);
  EXPECT_EQ(in.error().code, ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace tandem::input
