// A sensor's life: open and claim, start and stop, the upkeep on the event thread (unplug, replug,
// stall, accelerometer) and the identity check after each replug.

#include <algorithm>

#include "control.hpp"
#include "kinect/usb.hpp"
#include "motor.hpp"
#include "transfer_pool.hpp"
#include "usb_internal.hpp"

namespace tandem::kinect {

using detail::usbError;
using detail::usbFailure;

KinectSensor::KinectSensor(std::shared_ptr<UsbContext> ctx, DeviceDescription desc,
                           KinectOptions options)
    : ctx_(std::move(ctx)),
      options_(options),
      openedSerial_(desc.serial),
      desc_(std::move(desc)),
      control_(std::make_unique<detail::CameraControl>()),
      bus_(desc_.bus),
      motorBus_(desc_.motorBus),
      table_(DepthTable::fromZeroPlane({})) {
  info_.model = modelName(desc_.model);
  info_.serial = desc_.serial;
  info_.bus = desc_.bus;
  for (auto& s : slots_) s.mm.assign(kDepthPixels, 0);
  for (auto& g : gravity_) g.store(0.0f);
}

KinectSensor::~KinectSensor() {
  ctx_->detach(this);  // no upkeep from now on
  std::lock_guard lock(controlMutex_);
  wantStreaming_.store(false);
  stopStream(true);
  dropHandles();
}

// ---- handles ----------------------------------------------------------------------------------

Result<void> KinectSensor::openHandles() {
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx_->raw(), &list);
  if (n < 0)
    return fail(ErrorCode::Io, "cannot list USB devices: " + usbError(static_cast<int>(n)));
  libusb_device* cam = nullptr;
  libusb_device* mot = nullptr;
  bool hasMotor;
  {
    std::lock_guard lock(infoMutex_);
    hasMotor = desc_.hasMotor;
  }
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) != 0 || d.idVendor != kVendorMicrosoft) continue;
    const std::string path = detail::busPath(list[i]);
    UsbNode node;
    node.vendor = d.idVendor;
    node.product = d.idProduct;
    if (isCameraNode(node) && path == bus_) cam = list[i];
    if (hasMotor && isMotorNode(node) && path == motorBus_) mot = list[i];
  }
  libusb_device_handle* camera = nullptr;
  int rc = LIBUSB_ERROR_NO_DEVICE;
  if (cam) rc = libusb_open(cam, &camera);
  std::uint8_t address = 0;
  if (rc == 0) {
    const int ps = libusb_get_max_iso_packet_size(cam, kDepthEndpoint);
    packetSize_ = ps > 0 ? ps : kMaxIsoPacket;
    address = libusb_get_device_address(cam);
  }
  libusb_device_handle* motor = nullptr;
  if (rc == 0 && mot && libusb_open(mot, &motor) != 0) motor = nullptr;  // motor is optional
  libusb_free_device_list(list, 1);
  if (!cam) return fail(ErrorCode::NotFound, "no Kinect camera at " + bus_);
  if (rc != 0) return std::unexpected(usbFailure(rc, bus_));
  if (motor) motor_ = std::make_shared<detail::DeviceHandle>(motor, false);

  // facts §1.2: gspca_kinect may hold interface 0; detach it and re-attach on close.
  bool reattach = false;
  if (libusb_kernel_driver_active(camera, 0) == 1) {
    rc = libusb_detach_kernel_driver(camera, 0);
    if (rc != 0) {
      libusb_close(camera);
      motor_.reset();
      return fail(ErrorCode::Busy, "the kernel driver gspca_kinect holds the Kinect at " + bus_ +
                                       " and cannot be detached (" + usbError(rc) +
                                       "): run `modprobe -r gspca_kinect` or blacklist it");
    }
    reattach = true;
  }
  rc = libusb_claim_interface(camera, 0);
  if (rc != 0) {
    if (reattach) libusb_attach_kernel_driver(camera, 0);
    libusb_close(camera);
    motor_.reset();
    if (rc == LIBUSB_ERROR_BUSY) {
      return fail(ErrorCode::Busy, "the Kinect at " + bus_ +
                                       " is claimed by another program (another tandem, or a "
                                       "libfreenect application): close it");
    }
    return std::unexpected(usbFailure(rc, bus_));
  }
  camera_ = std::make_shared<detail::DeviceHandle>(camera, true);
  if (reattach) camera_->reattachKernelDriverOnClose();
  DeviceDescription now;
  {
    std::lock_guard lock(infoMutex_);
    desc_.address = address;
    now = desc_;
  }
  if (now.model == Model::Kinect1517) {  // facts §1.3: K4W streams on alternate setting 1
    rc = libusb_set_interface_alt_setting(camera, 0, 1);
    if (rc != 0) {
      dropHandles();
      return std::unexpected(usbFailure(rc, bus_));
    }
  }
  control_->bind(camera, bus_, options_.controlTimeout);
  dead_.store(false);
  return {};
}

void KinectSensor::dropHandles() noexcept {
  control_->unbind();
  // The pool keeps its own reference while transfers may be in flight.
  if (pool_) pool_->releaseHandle();
  camera_.reset();
  motor_.reset();
}

void KinectSensor::goDisconnected(const char* why) noexcept {
  stopStream(false);
  dropHandles();
  haveGravity_.store(false, std::memory_order_release);
  state_.store(SensorState::Disconnected);
  setFault(std::string("unplugged: the Kinect at ") + bus_ + " went away (" + why + ")");
  nextReconnect_ = monotonicNow() + options_.reconnectEvery;
}

// Called with the handles open and no stream running.
void KinectSensor::readDepthParameters() {
  const auto p = control_->readDepthParameters();
  fallbackDepth_.store(p.fallback);
  table_ = p.fallback ? DepthTable::fallback() : DepthTable::fromZeroPlane(p.zeroPlane);
  Intrinsics in;
  // facts §4.3: f = reference_distance / (2 reference_pixel_size) for the 640x480 image.
  in.fx = in.fy = p.zeroPlane.referenceDistance / (2.0f * p.zeroPlane.referencePixelSize);
  in.cx = 319.5f;
  in.cy = 239.5f;
  streamIntrinsics_ = in;
  std::lock_guard lock(infoMutex_);
  zeroPlane_ = p.zeroPlane;
  intrinsics_ = in;
}

// After a replug: the same port may now hold another Kinect (facts §1.1 for where the serial is).
Result<void> KinectSensor::reopen(bool checkIdentity) {
  if (auto r = openHandles(); !r) return r;
  if (checkIdentity) {
    auto list = ctx_->enumerate();
    if (list) {
      for (const auto& d : *list) {
        if (d.bus == bus_) noteIdentity(d.serial);
      }
    }
  }
  readDepthParameters();
  return {};
}

void KinectSensor::noteIdentity(const std::string& serial) {
  if (serialIsBlank(serial)) return;  // cannot tell (no permission, or a 1473 without audio)
  std::string previous;
  {
    std::lock_guard lock(infoMutex_);
    previous = desc_.serial;
    if (serial == previous) return;
    desc_.serial = serial;
    replacedBy_ = serial;
  }
  if (serialIsBlank(previous)) return;  // first time it could be read: not a replacement
  calibrationInvalid_.store(true);
  replacements_.fetch_add(1);
  setFault("replaced: the Kinect at " + bus_ + " is now serial " + serial + ", was " + previous +
           ": its calibration is invalid");
}

std::string KinectSensor::replacedBy() const {
  std::lock_guard lock(infoMutex_);
  return calibrationInvalid_.load() ? replacedBy_ : std::string();
}

void KinectSensor::identityNow(std::string& serial, std::string& bus) const noexcept {
  {
    std::lock_guard lock(infoMutex_);
    serial.assign(desc_.serial);
  }
  bus.assign(bus_);
}

void KinectSensor::acknowledgeReplacement() {
  calibrationInvalid_.store(false);
}

DeviceDescription KinectSensor::description() const {
  std::lock_guard lock(infoMutex_);
  return desc_;
}

ZeroPlaneParams KinectSensor::zeroPlane() const {
  std::lock_guard lock(infoMutex_);
  return zeroPlane_;
}

Intrinsics KinectSensor::intrinsics() const noexcept {
  std::lock_guard lock(infoMutex_);
  return intrinsics_;
}

Result<void> KinectSensor::probeCamera() {
  auto r = control_->readRegister(kDepthStartSequence[1].reg);  // the depth stream mode
  if (!r) return std::unexpected(r.error());
  return {};
}

// ---- start / stop -----------------------------------------------------------------------------

Result<void> KinectSensor::start() {
  std::lock_guard lock(controlMutex_);
  const auto st = state_.load();
  if ((st == SensorState::Streaming || st == SensorState::Stalled) && pool_ && !dead_.load())
    return {};
  wantStreaming_.store(true);  // a replug resumes a start that found the device gone
  Result<void> r = camera_ && !dead_.load() ? startStream() : fail(ErrorCode::Disconnected, "");
  if (!r && r.error().code == ErrorCode::Disconnected) {
    // Unplugged since the last look (maybe while stopped): open the port again.
    stopStream(false);
    dropHandles();
    if (auto o = reopen(true); o) {
      reconnects_.fetch_add(1);
      r = startStream();
    } else {
      r = std::unexpected(o.error());
    }
  }
  if (!r) {
    if (r.error().code == ErrorCode::Disconnected || r.error().code == ErrorCode::NotFound) {
      if (camera_) dropHandles();
      haveGravity_.store(false);
      state_.store(SensorState::Disconnected);
    } else {
      wantStreaming_.store(false);
      state_.store(SensorState::Failed);
    }
    setFault(r.error().message);
    return r;
  }
  return {};
}

void KinectSensor::stop() noexcept {
  std::lock_guard lock(controlMutex_);
  wantStreaming_.store(false);
  stopStream(true);
  state_.store(camera_ && !dead_.load() ? SensorState::Stopped : SensorState::Disconnected);
}

// ---- faults and counters ----------------------------------------------------------------------

std::string KinectSensor::lastFault() const {
  std::lock_guard lock(faultMutex_);
  return fault_;
}

void KinectSensor::setFault(std::string why) {
  std::lock_guard lock(faultMutex_);
  fault_ = std::move(why);
}

SensorCounters KinectSensor::counters() const noexcept {
  SensorCounters c;
  c.frames = frames_.load(std::memory_order_relaxed);
  c.dropped = replaced_.load(std::memory_order_relaxed) +
              lostFrames_.load(std::memory_order_relaxed) +
              wrongSize_.load(std::memory_order_relaxed);
  c.packetErrors = packetErrors_.load(std::memory_order_relaxed);
  c.reconnects = reconnects_.load(std::memory_order_relaxed);
  c.state = state_.load(std::memory_order_relaxed);
  return c;
}

StreamCounters KinectSensor::streamCounters() const noexcept {
  StreamCounters c;
  c.submitFailures = submitFailures_.load();
  c.refills = refills_.load();
  c.restarts = restarts_.load();
  c.transferErrors = transferErrors_.load();
  c.replaced = replaced_.load();
  c.lostFrames = lostFrames_.load();
  c.wrongSize = wrongSize_.load();
  c.abandonedPools = abandonedPools_.load();
  c.replacements = replacements_.load();
  return c;
}

AssemblerCounters KinectSensor::assemblerCounters() const noexcept {
  std::lock_guard lock(snapshotMutex_);
  return snapshot_;
}

std::optional<Vec3> KinectSensor::gravity() const noexcept {
  if (!haveGravity_.load(std::memory_order_acquire)) return std::nullopt;
  return Vec3(gravity_[0].load(), gravity_[1].load(), gravity_[2].load());
}

// ---- register and motor commands --------------------------------------------------------------

Result<void> KinectSensor::writeRegister(std::uint16_t reg, std::uint16_t value) {
  std::lock_guard lock(controlMutex_);
  return control_->writeRegister(reg, value);
}

Result<MotorState> KinectSensor::readMotorState() {
  std::lock_guard lock(controlMutex_);
  return readMotorStateLocked();
}

Result<MotorState> KinectSensor::readMotorStateLocked() {
  if (!motor_)
    return fail(ErrorCode::NotFound, "no motor device paired with the Kinect at " + bus_);
  auto s = detail::readMotor(motor_->get(), motorBus_, options_.controlTimeout);
  if (!s) {
    haveGravity_.store(false, std::memory_order_release);  // never a stale reading
    return s;
  }
  const auto g = s->gravity();
  for (std::size_t i = 0; i < 3; ++i) gravity_[i].store(g[i]);
  haveGravity_.store(true, std::memory_order_release);
  return s;
}

Result<void> KinectSensor::setTilt(double degrees) {
  std::lock_guard lock(controlMutex_);
  if (!motor_)
    return fail(ErrorCode::NotFound, "no motor device paired with the Kinect at " + bus_);
  return detail::writeTilt(motor_->get(), motorBus_, degrees, options_.controlTimeout);
}

Result<void> KinectSensor::setLed(Led led) {
  std::lock_guard lock(controlMutex_);
  if (!motor_)
    return fail(ErrorCode::NotFound, "no motor device paired with the Kinect at " + bus_);
  return detail::writeLed(motor_->get(), motorBus_, led, options_.controlTimeout);
}

// ---- upkeep on the event thread ---------------------------------------------------------------

void KinectSensor::maintain(MonotonicTime now) noexcept {
  std::unique_lock lock(controlMutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // a control call is running: never wait on the event thread

  if (camera_ && dead_.load()) {
    goDisconnected("LIBUSB_ERROR_NO_DEVICE");
    return;
  }
  if (!camera_) {
    // Replug: hotplug arrival or periodic polling; the port path names the sensor, the serial
    // tells whether it is still the same Kinect.
    if (now < nextReconnect_ && !ctx_->rescan_.load()) return;
    nextReconnect_ = now + options_.reconnectEvery;
    if (!reopen(true)) return;
    reconnects_.fetch_add(1);
    if (!calibrationInvalid_.load()) setFault({});
    if (!wantStreaming_.load()) {
      state_.store(SensorState::Stopped);
      nextProbe_ = now + options_.reconnectEvery;
      return;
    }
    if (auto r = startStream(); !r) {
      setFault("replugged but restart failed: " + r.error().message);
      stopStream(false);
      dropHandles();
      state_.store(SensorState::Disconnected);
    }
    return;
  }

  const auto st = state_.load();
  if (st == SensorState::Streaming || st == SensorState::Stalled) {
    maintainStream(now);
  } else if (!pool_ || pool_->idle()) {
    // Stopped (or failed) with the device open: nothing flows to tell of an unplug, so ask.
    if (now >= nextProbe_ || ctx_->rescan_.load()) {
      nextProbe_ = now + options_.reconnectEvery;
      if (auto r = probeCamera(); !r && r.error().code == ErrorCode::Disconnected) {
        goDisconnected("LIBUSB_ERROR_NO_DEVICE while stopped");
        return;
      }
    }
  }
  if (motor_ && now >= nextMotor_) {
    nextMotor_ = now + options_.motorEvery;
    if (auto r = readMotorStateLocked(); !r && r.error().code == ErrorCode::Disconnected) {
      nextProbe_ = now;  // the motor left: see whether the camera did too
    }
  }
}

void KinectSensor::maintainStream(MonotonicTime now) noexcept {
  if (pool_) {
    // A refused resubmission leaves a transfer idle: put it back rather than let the pool shrink.
    const int before = pool_->size() - pool_->inFlight();
    const int missing = pool_->refill();
    if (before > missing) refills_.fetch_add(static_cast<std::uint64_t>(before - missing));
    submitFailures_.store(submitFailuresBefore_ + pool_->resubmitFailures());
    transferErrors_.store(transferErrorsBefore_ + pool_->transferErrors());
    if (pool_->deviceGone()) dead_.store(true);
  }
  const auto silentUs = monotonicNowUs() - lastFrameUs_.load(std::memory_order_relaxed);
  const auto limitUs =
      std::chrono::duration_cast<std::chrono::microseconds>(options_.stallAfter).count();
  const bool quiet = silentUs > limitUs;
  if (state_.load() == SensorState::Stalled) {
    // A restart resets the silence clock; only a frame that arrived since the stall ends it.
    if (!quiet && frames_.load(std::memory_order_relaxed) != framesAtStall_) {
      state_.store(SensorState::Streaming);
      if (!calibrationInvalid_.load()) setFault({});
      return;
    }
  } else {
    if (!quiet) return;
    framesAtStall_ = frames_.load(std::memory_order_relaxed);
    // The reason first, then the state: whoever sees Stalled can read why.
    setFault("the Kinect at " + bus_ + " stopped sending frames");
    state_.store(SensorState::Stalled);
  }
  if (now < nextStallRestart_) return;
  nextStallRestart_ = now + options_.stallAfter;
  if (!pool_ || pool_->inFlight() < pool_->size()) {
    // Transfers missing that refill cannot bring back: stop and start the stream again.
    restarts_.fetch_add(1);
    stopStream(true);
    auto r = startStream();
    if (r) {
      state_.store(SensorState::Stalled);  // restarted, but stalled until its first frame
      return;
    }
    if (r.error().code == ErrorCode::Disconnected) {
      dead_.store(true);
      return;
    }
    stopStream(false);
    state_.store(SensorState::Stalled);  // still wanted: tried again after stallAfter
    setFault("the Kinect at " + bus_ + " stalled and could not restart: " + r.error().message);
    lastFrameUs_.store(monotonicNowUs() - limitUs - 1);
    return;
  }
  // Every transfer is out and nothing comes: nudge it, write the start sequence again.
  for (const auto& w : kDepthStartSequence) {
    if (!control_->writeRegister(w.reg, w.value)) break;
  }
}

}  // namespace tandem::kinect
