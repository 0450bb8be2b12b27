#pragma once
// The fixture of the usb tier: a umockdev testbed with fake Kinects, one UsbContext, and helpers
// that wait on wall-clock deadlines (facts §7.2: the fake's device node never blocks poll()).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fake_kinect.hpp"
#include "kinect/usb.hpp"

namespace tandem::kinect {
namespace test {

using namespace std::chrono_literals;
inline FakeKinectConfig kinectAt(int bus, int hubPort, int firstDevnum, std::string serial,
                                 std::shared_ptr<FakeBus> shared = nullptr) {
  FakeKinectConfig c;
  c.bus = bus;
  c.hubPort = hubPort;
  c.firstDevnum = firstDevnum;
  c.serial = std::move(serial);
  c.sharedBus = std::move(shared);
  return c;
}

inline KinectOptions withOption(std::chrono::milliseconds KinectOptions::*field,
                                std::chrono::milliseconds v) {
  KinectOptions o;
  o.*field = v;
  return o;
}

template <class Pred>
bool waitFor(Pred pred, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

class KinectUsb : public ::testing::Test {
 protected:
  void SetUp() override {
    testbed_ = createTestbed();
    if (!inMockEnvironment()) {
      if (tierRequired("usb")) {
        GTEST_FAIL() << "TANDEM_REQUIRE_TIERS names usb, but this is not under umockdev-wrapper "
                        "(libumockdev-preload not loaded): install the umockdev package";
      }
      GTEST_SKIP() << "not under umockdev-wrapper (libumockdev-preload not loaded): the usb tier "
                      "needs the umockdev package; run through ctest";
    }
  }
  void TearDown() override {
    sensors_.clear();
    ctx_.reset();
    fakes_.clear();
    destroyTestbed(testbed_);
  }

  FakeKinect& addKinect(FakeKinectConfig c) {
    fakes_.push_back(std::make_unique<FakeKinect>(testbed_, std::move(c)));
    return *fakes_.back();
  }
  UsbContext& context() {
    if (!ctx_) {
      auto c = UsbContext::create();
      EXPECT_TRUE(c) << c.error().message;
      ctx_ = *c;
    }
    return *ctx_;
  }
  std::vector<DeviceDescription> enumerate() {
    auto list = context().enumerate();
    EXPECT_TRUE(list) << list.error().message;
    return list ? *list : std::vector<DeviceDescription>{};
  }
  KinectSensor& openFirst(KinectOptions o = {}) { return open(0, o); }
  KinectSensor& open(std::size_t index, KinectOptions o = {}) {
    const auto list = enumerate();
    if (list.size() <= index) throw std::runtime_error("no such Kinect");
    auto s = context().open(list[index], o);
    if (!s) throw std::runtime_error(s.error().message);
    sensors_.push_back(std::move(*s));
    return *sensors_.back();
  }

  // The mm image of each pattern the fake can send, through the driver's own table.
  std::vector<std::vector<std::uint16_t>> expectedFrames(const KinectSensor& s) {
    const auto table = DepthTable::fromZeroPlane(s.zeroPlane());
    std::vector<std::vector<std::uint16_t>> frames(FakeKinect::kPatternFrames);
    for (int n = 0; n < FakeKinect::kPatternFrames; ++n) {
      frames[static_cast<std::size_t>(n)].resize(kDepthPixels);
      for (std::size_t i = 0; i < kDepthPixels; ++i) {
        frames[static_cast<std::size_t>(n)][i] = table[FakeKinect::patternRaw(i, n)];
      }
    }
    return frames;
  }

  // Takes frames for the given time, or until `enough` frames were taken; returns how many matched
  // a pattern exactly and how many not.
  std::pair<int, int> collect(KinectSensor& s, std::chrono::milliseconds time,
                              int enough = 1 << 30) {
    const auto want = expectedFrames(s);
    DepthImage img;
    img.configure(s.intrinsics());
    int good = 0, bad = 0;
    const auto deadline = std::chrono::steady_clock::now() + time;
    while (std::chrono::steady_clock::now() < deadline && good + bad < enough) {
      if (s.takeLatest(img)) {
        const bool match = std::any_of(want.begin(), want.end(),
                                       [&](const auto& w) { return w == img.millimetres; });
        (match ? good : bad)++;
      }
      std::this_thread::sleep_for(2ms);
    }
    return {good, bad};
  }

  UMockdevTestbed* testbed_ = nullptr;
  std::vector<std::unique_ptr<FakeKinect>> fakes_;
  std::shared_ptr<UsbContext> ctx_;
  std::vector<std::unique_ptr<KinectSensor>> sensors_;
};

}  // namespace test
}  // namespace tandem::kinect
