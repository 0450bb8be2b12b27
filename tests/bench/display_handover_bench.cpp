// The loop's side of a frame drawn on the render thread (firmware/src/loop/threaded_screen.hpp):
// lending the screen (show) and taking the answer (onCompletion). Budget: a few microseconds,
// whatever the drawing costs, since the loop never waits on it. The render side here draws
// nothing: the round trip is the hand-over and the two threads' wake-ups.

#include <benchmark/benchmark.h>
#include <poll.h>

#include <memory>

#include "kiosk_harness.hpp"
#include "loop/threaded_screen.hpp"

namespace {

using namespace tandem;

class InstantSide final : public loop::RenderSide {
 public:
  loop::ScreenSink& sink() noexcept override { return sink_; }

 private:
  test::InstantScreen sink_;
};

std::unique_ptr<loop::ThreadedScreen> started(loop::Clock& clock) {
  auto s = loop::ThreadedScreen::start(
      clock, [](loop::ThreadedScreen&) -> Result<std::unique_ptr<loop::RenderSide>> {
        return std::make_unique<InstantSide>();
      });
  return s ? std::move(*s) : nullptr;
}

// show() alone: what the loop's step spends to hand a frame over.
void BM_LendAFrame(benchmark::State& state) {
  loop::SteadyClock clock;
  auto screen = started(clock);
  const display::Screen frame = display::SessionScreen{};
  pollfd p{screen->completionFd(), POLLIN, 0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(screen->show(frame));
    state.PauseTiming();
    ::poll(&p, 1, 1000);
    screen->onCompletion();
    state.ResumeTiming();
  }
}
BENCHMARK(BM_LendAFrame);

// Lending, the render thread's answer, and taking it: one frame's round trip.
void BM_LendAndTakeTheAnswer(benchmark::State& state) {
  loop::SteadyClock clock;
  auto screen = started(clock);
  const display::Screen frame = display::SessionScreen{};
  pollfd p{screen->completionFd(), POLLIN, 0};
  for (auto _ : state) {
    screen->show(frame);
    ::poll(&p, 1, 1000);
    benchmark::DoNotOptimize(screen->onCompletion());
  }
}
BENCHMARK(BM_LendAndTakeTheAnswer);

}  // namespace
