#pragma once
// The Kinect v1 transport on libusb-1.0: enumeration and sibling pairing, one event thread for all
// devices, a fixed pool of isochronous transfers per depth stream, motor/LED/accelerometer on the
// 1414, unplug and replug at any moment, and failures with a clear message and a distinct
// ErrorCode. The parts live in drivers/kinect/src by role: usb_context.cpp (context, hotplug, the
// event thread), enumeration.cpp and pairing.cpp (which devices make a Kinect), control.cpp
// (camera control transfers), transfer_pool.cpp and depth_stream.cpp (the depth stream),
// motor.cpp, and kinect_sensor.cpp (a sensor's life: open, start, stop, upkeep, replug).

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/base/clock.hpp"
#include "core/result.hpp"
#include "core/sensor.hpp"
#include "kinect/pairing.hpp"
#include "kinect/protocol.hpp"

struct libusb_context;
struct libusb_transfer;

namespace tandem::kinect {

namespace detail {
class CameraControl;
class DeviceHandle;
class TransferPool;
}  // namespace detail

// The udev rule that grants access to the sensors (systemd/60-tandem-kinect.rules).
inline constexpr const char* kUdevRuleName = "60-tandem-kinect.rules";

struct KinectOptions {
  int transfers = 16;  // facts §3.1: Linux 16 x 16
  int packetsPerTransfer = 16;
  std::chrono::milliseconds controlTimeout{500};
  std::chrono::milliseconds stallAfter{2000};     // no frame for this long: Stalled
  std::chrono::milliseconds reconnectEvery{500};  // replug polling, and the liveness probe while
                                                  // stopped (when hotplug says nothing)
  std::chrono::milliseconds motorEvery{250};      // accelerometer refresh
  // How long stop() waits for cancelled transfers to come back. Past it the pool (transfers,
  // buffers, device handle) is handed to the UsbContext, which frees it once every callback ran.
  std::chrono::milliseconds cancelTimeout{2000};
};

class KinectSensor;

// Owns the libusb context and the one event thread that runs every sensor's callbacks and upkeep
// (reconnect, stall detection, accelerometer), and keeps the transfer pools whose cancel outlived
// their sensor's wait until the kernel has given every transfer back. Create it before opening
// sensors; each sensor holds it, so it outlives them.
// \context any thread may enumerate() and open(); the event thread is private.
class UsbContext {
 public:
  static Result<std::shared_ptr<UsbContext>> create();
  ~UsbContext();
  UsbContext(const UsbContext&) = delete;
  UsbContext& operator=(const UsbContext&) = delete;

  // Attached cameras with their motor siblings. Cameras that cannot be opened still appear (with
  // an empty serial); open() then reports the cause.
  Result<std::vector<DeviceDescription>> enumerate();
  Result<std::unique_ptr<KinectSensor>> open(const DeviceDescription& device,
                                             const KinectOptions& options = {});

  libusb_context* raw() const noexcept { return ctx_; }
  bool onEventThread() const noexcept { return std::this_thread::get_id() == eventThreadId_; }
  bool hotplugAvailable() const noexcept { return hotplug_; }
  void requestRescan() noexcept { rescan_.store(true, std::memory_order_relaxed); }

  // Pools handed over by a stream whose cancel was slow, still waiting for their transfers.
  std::size_t pendingPools() const;
  // Pools still in flight when a context was destroyed: deliberately never freed (the kernel may
  // still write into them), process-wide.
  static std::uint64_t leakedPools() noexcept;

 private:
  friend class KinectSensor;
  UsbContext() = default;
  void run();
  void attach(KinectSensor* s);
  void detach(KinectSensor* s);
  void adopt(std::shared_ptr<detail::TransferPool> pool);
  void reapPools() noexcept;  // event thread

  libusb_context* ctx_ = nullptr;
  std::weak_ptr<UsbContext> self_;
  std::mutex sensorsMutex_;
  std::vector<KinectSensor*> sensors_;
  mutable std::mutex poolsMutex_;
  std::vector<std::shared_ptr<detail::TransferPool>> pools_;
  std::atomic<bool> quit_{false};
  std::atomic<bool> rescan_{false};
  bool hotplug_ = false;
  int hotplugHandle_ = 0;
  std::thread thread_;
  std::thread::id eventThreadId_;
};

// What the depth stream did besides delivering frames: each figure counts events, one per event.
struct StreamCounters {
  std::uint64_t submitFailures = 0;  // iso submissions refused with anything but NO_DEVICE
  std::uint64_t refills = 0;         // transfers put back into flight by the upkeep
  std::uint64_t restarts = 0;        // stream stopped and started again (stall with transfers
                                     // missing)
  std::uint64_t transferErrors = 0;  // whole transfers completed with an error status
  std::uint64_t replaced = 0;        // complete frames replaced before the loop took them
  std::uint64_t lostFrames = 0;      // frames abandoned in assembly (a resync)
  std::uint64_t wrongSize = 0;       // frames not delivered for a size mismatch
  std::uint64_t abandonedPools = 0;  // stops whose cancel outlived cancelTimeout
  std::uint64_t replacements = 0;    // replugs that brought a Kinect with another serial
};

// One Kinect camera (and its motor on a 1414) as a FrameSource (SPEC §3.1), depth level. Frames
// flow from the iso callback (assembled, unpacked and converted to mm there) through a triple
// buffer to take(): the newest complete frame wins, replaced frames count as dropped. The triple
// buffer offers no descriptor, so the loop looks every kPollUs (about 1/16 of a frame period: a
// frame waits at most that long, far below the latency budget, at the cost of a cheap check).
// Unplugged (streaming or not), it goes Disconnected and lets go of the device; a replug on the
// same port (hotplug or polling) opens it again, reads its serial and depth parameters again, and
// resumes streaming if it was. A Kinect with another serial on that port is reported: replacedBy()
// names it and calibrationInvalid() stays true until acknowledgeReplacement().
// \context start()/stop()/setTilt()/setLed() from one control thread; take(), takeLatest(),
// counters() and gravity() from the frame loop (never block, never allocate); callbacks on the
// event thread.
class KinectSensor final : public FrameSource {
 public:
  static constexpr std::int64_t kPollUs = 2'000;

  ~KinectSensor() override;
  KinectSensor(const KinectSensor&) = delete;
  KinectSensor& operator=(const KinectSensor&) = delete;

  // The identity at open (the serial may since have changed: see replacedBy()).
  const SensorInfo& info() const override { return info_; }
  SourceLevel level() const noexcept override { return SourceLevel::Depth; }
  Intrinsics intrinsics() const noexcept override;
  // Starts streaming; a sensor that was unplugged meanwhile is opened again first. A start that
  // fails because the device is gone leaves the wish to stream: a replug resumes it.
  Result<void> start() override;
  void stop() noexcept override;
  int readyFd() const noexcept override { return -1; }
  std::int64_t nextDueUs(std::int64_t nowUs) const noexcept override { return nowUs + kPollUs; }
  bool take(SensorFrame& out) noexcept override;
  // take()'s depth image alone (out configured for intrinsics()).
  bool takeLatest(DepthImage& out) noexcept;
  SensorCounters counters() const noexcept override;
  // Absent while disconnected, or when the last accelerometer read failed.
  std::optional<Vec3> gravity() const noexcept override;

  DeviceDescription description() const;  // now: the address changes with each replug
  ZeroPlaneParams zeroPlane() const;
  bool usingFallbackDepth() const noexcept { return fallbackDepth_.load(); }
  AssemblerCounters assemblerCounters() const noexcept;
  StreamCounters streamCounters() const noexcept;
  // The reason of the last fault (unplug, stall, failed restart, replacement); empty when none.
  std::string lastFault() const;

  // A replug brought a Kinect with another serial: its calibration does not apply.
  bool calibrationInvalid() const noexcept override { return calibrationInvalid_.load(); }
  std::string replacedBy() const;  // the serial that took the port, empty when none
  void acknowledgeReplacement();   // calibrated again: clears calibrationInvalid()
  void acknowledgeCalibration() noexcept override { acknowledgeReplacement(); }
  // The serial read at the last replug (the one at open until then) and the port watched.
  void identityNow(std::string& serial, std::string& bus) const noexcept override;

  Result<void> setTilt(double degrees);
  Result<void> setLed(Led led);
  Result<MotorState> readMotorState();
  Result<void> writeRegister(std::uint16_t reg, std::uint16_t value);

 private:
  friend class UsbContext;
  KinectSensor(std::shared_ptr<UsbContext> ctx, DeviceDescription desc, KinectOptions options);
  // kinect_sensor.cpp; all with controlMutex_ held
  Result<void> openHandles();
  Result<void> reopen(bool checkIdentity);
  void dropHandles() noexcept;
  void goDisconnected(const char* why) noexcept;
  void readDepthParameters();
  void noteIdentity(const std::string& serial);
  Result<void> probeCamera();
  void maintain(MonotonicTime now) noexcept;  // event thread
  void maintainStream(MonotonicTime now) noexcept;
  void setFault(std::string why);
  Result<MotorState> readMotorStateLocked();
  // depth_stream.cpp
  Result<void> startStream();
  void stopStream(bool writeRegisters) noexcept;
  bool onPacketsForPool(const libusb_transfer& t) noexcept;  // event thread, pool lock held
  void publishFrame() noexcept;

  std::shared_ptr<UsbContext> ctx_;
  KinectOptions options_;
  SensorInfo info_;
  std::string openedSerial_;

  mutable std::mutex infoMutex_;  // desc_, zeroPlane_, intrinsics_, replacedBy_
  DeviceDescription desc_;
  ZeroPlaneParams zeroPlane_;
  Intrinsics intrinsics_;
  std::string replacedBy_;
  std::atomic<bool> fallbackDepth_{false};
  std::atomic<bool> calibrationInvalid_{false};

  // controlMutex_ held (or the event thread inside a callback, ordered by the pool's lock)
  std::shared_ptr<detail::DeviceHandle> camera_;
  std::shared_ptr<detail::DeviceHandle> motor_;
  std::unique_ptr<detail::CameraControl> control_;
  std::shared_ptr<detail::TransferPool> pool_;
  std::string bus_;                       // desc_.bus, fixed: the port this sensor watches
  std::string motorBus_;                  // desc_.motorBus
  int packetSize_ = kMaxIsoPacket;        // of the open device
  int streamPacketSize_ = kMaxIsoPacket;  // of the running pool (event thread reads it)
  DepthTable table_;
  Intrinsics streamIntrinsics_;  // copied into every frame

  FrameAssembler assembler_;          // event thread only (while a pool runs)
  mutable std::mutex snapshotMutex_;  // try_lock on the event thread: never waits there
  AssemblerCounters snapshot_;
  // Triple buffer of millimetre frames: back_ (event thread), front_ (loop), middle_ shared.
  struct Slot {
    std::vector<std::uint16_t> mm;
    Intrinsics intrinsics;
    std::int64_t timestampUs = 0;
    std::uint32_t sequence = 0;
  };
  std::array<Slot, 3> slots_;
  std::uint32_t back_ = 0;
  std::uint32_t front_ = 1;
  std::atomic<std::uint32_t> middle_{2};  // index, | kFresh when unread
  std::uint32_t frameSequence_ = 0;

  std::atomic<std::uint64_t> frames_{0};
  std::atomic<std::uint64_t> replaced_{0};
  std::atomic<std::uint64_t> lostFrames_{0};
  std::atomic<std::uint64_t> wrongSize_{0};
  std::atomic<std::uint64_t> packetErrors_{0};
  std::atomic<std::uint64_t> reconnects_{0};
  std::atomic<std::uint64_t> restarts_{0};
  std::atomic<std::uint64_t> refills_{0};
  std::atomic<std::uint64_t> abandonedPools_{0};
  std::atomic<std::uint64_t> replacements_{0};
  std::uint64_t submitFailuresBefore_ = 0;  // of abandoned pools; controlMutex_ held
  std::uint64_t transferErrorsBefore_ = 0;
  std::atomic<std::uint64_t> submitFailures_{0};  // published copy for counters
  std::atomic<std::uint64_t> transferErrors_{0};
  std::atomic<SensorState> state_{SensorState::Stopped};
  std::atomic<std::int64_t> lastFrameUs_{0};
  std::atomic<bool> wantStreaming_{false};
  std::atomic<bool> dead_{false};
  std::atomic<bool> haveGravity_{false};
  std::array<std::atomic<float>, 3> gravity_{};
  MonotonicTime nextMotor_{};
  MonotonicTime nextReconnect_{};
  MonotonicTime nextProbe_{};
  MonotonicTime nextStallRestart_{};
  std::uint64_t framesAtStall_ = 0;  // a stall ends only when a frame arrives after it began

  mutable std::mutex controlMutex_;  // start/stop/maintain/commands
  mutable std::mutex faultMutex_;
  std::string fault_;
};

}  // namespace tandem::kinect
