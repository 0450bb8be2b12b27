#include "fake_kinect.hpp"

#include <umockdev.h>

#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "packetiser.hpp"

namespace tandem::kinect::test {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kSlotsPerFrame = 267;  // 8,000 microframes/s / 30 fps, facts §3.3
constexpr int kIsoReserve = 2 * 1920;        // both endpoints of alt 0 (facts §6.1, xHCI case)
constexpr auto kMicroframe = std::chrono::microseconds(125);

void putLe16(std::vector<std::uint8_t>& v, std::uint16_t x) {
  v.push_back(static_cast<std::uint8_t>(x & 0xFF));
  v.push_back(static_cast<std::uint8_t>(x >> 8));
}

std::vector<std::uint8_t> cameraDescriptors(std::uint16_t pid, std::uint16_t bcd) {
  std::vector<std::uint8_t> d = {
      // device: USB 2.0, ep0 64, 045e:02ae, bcdDevice 0x010b, strings 2/1/3, 1 config (§1.3)
      0x12, 0x01, 0x00, 0x02, 0x00, 0x00, 0x00, 0x40, 0x5E, 0x04, 0xAE, 0x02, 0x0B, 0x01, 0x02,
      0x01, 0x03, 0x01,
      // configuration: 32 bytes, 1 interface, value 1, self-powered, 16 mA
      0x09, 0x02, 0x20, 0x00, 0x01, 0x01, 0x00, 0xC0, 0x08,
      // interface 0 alt 0, 2 endpoints, vendor class
      0x09, 0x04, 0x00, 0x00, 0x02, 0xFF, 0xFF, 0xFF, 0x00,
      // EP 0x81 and 0x82 iso IN, 0x0BC0, interval 1
      0x07, 0x05, 0x81, 0x01, 0xC0, 0x0B, 0x01, 0x07, 0x05, 0x82, 0x01, 0xC0, 0x0B, 0x01};
  d[10] = static_cast<std::uint8_t>(pid & 0xFF);
  d[11] = static_cast<std::uint8_t>(pid >> 8);
  d[12] = static_cast<std::uint8_t>(bcd & 0xFF);
  d[13] = static_cast<std::uint8_t>(bcd >> 8);
  return d;
}

std::vector<std::uint8_t> motorDescriptors() {
  return {0x12, 0x01, 0x00, 0x02, 0x00, 0x00, 0x00, 0x08, 0x5E, 0x04, 0xB0, 0x02,
          0x05, 0x01, 0x02, 0x01, 0x00, 0x01, 0x09, 0x02, 0x12, 0x00, 0x01, 0x01,
          0x00, 0xC0, 0x32, 0x09, 0x04, 0x00, 0x00, 0x00, 0xFF, 0x00, 0x00, 0x00};
}

// Audio 02ad after firmware upload: 2 interfaces (facts §1.2); serial string 3.
std::vector<std::uint8_t> audioDescriptors() {
  return {0x12, 0x01, 0x00, 0x02, 0x00, 0x00, 0x00, 0x40, 0x5E, 0x04, 0xAD, 0x02, 0x00, 0x01, 0x02,
          0x01, 0x03, 0x01, 0x09, 0x02, 0x1B, 0x00, 0x02, 0x01, 0x00, 0xC0, 0x32, 0x09, 0x04, 0x00,
          0x00, 0x00, 0xFF, 0x00, 0x00, 0x00, 0x09, 0x04, 0x01, 0x00, 0x00, 0xFF, 0x00, 0x00, 0x00};
}

std::vector<std::uint8_t> hubDescriptors() {
  return {0x12, 0x01, 0x00, 0x02, 0x09, 0x00, 0x01, 0x40, 0x09, 0x04, 0x5A, 0x00, 0x00, 0x01, 0x00,
          0x00, 0x00, 0x01, 0x09, 0x02, 0x19, 0x00, 0x01, 0x01, 0x00, 0xE0, 0x00, 0x09, 0x04, 0x00,
          0x00, 0x01, 0x09, 0x00, 0x00, 0x00, 0x07, 0x05, 0x81, 0x03, 0x01, 0x00, 0x0C};
}

std::vector<std::uint8_t> stringDescriptor(const std::string& s) {
  std::vector<std::uint8_t> d{static_cast<std::uint8_t>(2 + 2 * s.size()), 0x03};
  for (char c : s) putLe16(d, static_cast<std::uint16_t>(c));
  return d;
}

std::uint16_t le16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

usbdevfs_urb* urbOf(UMockdevIoctlData* d) {
  return reinterpret_cast<usbdevfs_urb*>(d->data);
}

}  // namespace

UMockdevTestbed* createTestbed() {
  return umockdev_testbed_new();
}
bool inMockEnvironment() {
  return umockdev_in_mock_environment() != FALSE;
}
bool tierRequired(const char* tier) {
  const char* env = std::getenv("TANDEM_REQUIRE_TIERS");
  if (!env) return false;
  const std::string list = env;
  const std::string want = tier;
  std::size_t at = 0;
  while (at <= list.size()) {
    const auto comma = std::min(list.find(',', at), list.size());
    if (list.compare(at, comma - at, want) == 0 && comma - at == want.size()) return true;
    at = comma + 1;
  }
  return false;
}
void destroyTestbed(UMockdevTestbed* tb) {
  if (tb) g_object_unref(tb);
}

std::uint16_t FakeKinect::patternRaw(std::size_t pixel, int pattern) {
  // Raw 600..1049: the range where the mm table is strictly increasing, so mm identify raw.
  return static_cast<std::uint16_t>(
      600 + (pixel * 7 + static_cast<std::size_t>(pattern) * 131 + (pixel / 640) * 3) % 450);
}

FakeKinect::FakeKinect(UMockdevTestbed* testbed, FakeKinectConfig config)
    : testbed_(testbed), config_(std::move(config)) {
  for (int n = 0; n < kPatternFrames; ++n) {
    std::vector<std::uint16_t> raw(kPixels);
    for (std::size_t i = 0; i < kPixels; ++i) raw[i] = patternRaw(i, n);
    packedFrames_.push_back(pack11(raw));
  }
  if (!config_.sharedBus) config_.sharedBus = std::make_shared<FakeBus>();
  const std::string hub = std::to_string(config_.bus) + "-" + std::to_string(config_.hubPort);
  std::string hubNode;
  addDevice(hub, config_.firstDevnum, hubDescriptors(), "0409", "005a", "0100", "480", hubNode);
  addSiblings(0);
  if (config_.withAudio) {
    addDevice(hub + ".3", config_.firstDevnum + 3, audioDescriptors(), "045e", "02ad", "0100",
              "480", audioNode_);
  }
  GError* err = nullptr;
  cameraHandler_ = umockdev_ioctl_base_new();
  g_signal_connect(cameraHandler_, "handle-ioctl", G_CALLBACK(onCameraIoctl), this);
  if (!umockdev_testbed_attach_ioctl(testbed_, cameraNode_.c_str(), cameraHandler_, &err)) {
    throw std::runtime_error(std::string("attach_ioctl: ") + (err ? err->message : "?"));
  }
  if (config_.withMotor) {
    motorHandler_ = umockdev_ioctl_base_new();
    g_signal_connect(motorHandler_, "handle-ioctl", G_CALLBACK(onMotorIoctl), this);
    if (!umockdev_testbed_attach_ioctl(testbed_, motorNode_.c_str(), motorHandler_, &err)) {
      throw std::runtime_error(std::string("attach_ioctl: ") + (err ? err->message : "?"));
    }
  }
  if (config_.withAudio) {
    audioHandler_ = umockdev_ioctl_base_new();
    g_signal_connect(audioHandler_, "handle-ioctl", G_CALLBACK(onAudioIoctl), this);
    if (!umockdev_testbed_attach_ioctl(testbed_, audioNode_.c_str(), audioHandler_, &err)) {
      throw std::runtime_error(std::string("attach_ioctl: ") + (err ? err->message : "?"));
    }
  }
}

void FakeKinect::addSiblings(int devnumShift) {
  const std::string hub = std::to_string(config_.bus) + "-" + std::to_string(config_.hubPort);
  char pid[8], bcd[8];
  std::snprintf(pid, sizeof pid, "%04x", config_.productId);
  std::snprintf(bcd, sizeof bcd, "%04x", config_.bcdDevice);
  cameraSys_ = addDevice(hub + ".1", config_.firstDevnum + 1 + devnumShift,
                         cameraDescriptors(config_.productId, config_.bcdDevice), "045e", pid, bcd,
                         "480", cameraNode_);
  if (config_.withMotor) {
    motorSys_ = addDevice(hub + ".2", config_.firstDevnum + 2 + devnumShift, motorDescriptors(),
                          "045e", "02b0", "0105", "12", motorNode_);
  }
}

void FakeKinect::removeFromBus() {
  umockdev_testbed_detach_ioctl(testbed_, cameraNode_.c_str(), nullptr);
  if (motorHandler_) umockdev_testbed_detach_ioctl(testbed_, motorNode_.c_str(), nullptr);
  for (const auto* sys : {&cameraSys_, &motorSys_}) {
    if (sys->empty()) continue;
    umockdev_testbed_uevent(testbed_, sys->c_str(), "remove");
    umockdev_testbed_remove_device(testbed_, sys->c_str());
  }
  attached_ = false;
}

void FakeKinect::plugBackIn() {
  {
    std::lock_guard lock(mutex_);
    for (auto& q : done_) {
      for (auto& u : q) releaseUrb(u);
      q.clear();
    }
  }
  replug();
  // The kernel gives replugged devices new addresses. The handlers listen on the new nodes before
  // the devices appear, so that nobody opens a node that is not served yet.
  const int kShift = (++plugIns_ % 2) * 10;  // alternate between two addresses
  auto node = [&](int devnum) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "/dev/bus/usb/%03d/%03d", config_.bus, devnum);
    return std::string(buf);
  };
  GError* err = nullptr;
  umockdev_testbed_attach_ioctl(testbed_, node(config_.firstDevnum + 1 + kShift).c_str(),
                                cameraHandler_, &err);
  if (motorHandler_) {
    umockdev_testbed_attach_ioctl(testbed_, node(config_.firstDevnum + 2 + kShift).c_str(),
                                  motorHandler_, &err);
  }
  addSiblings(kShift);
  attached_ = true;
  umockdev_testbed_uevent(testbed_, cameraSys_.c_str(), "add");
  if (!motorSys_.empty()) umockdev_testbed_uevent(testbed_, motorSys_.c_str(), "add");
}

FakeKinect::~FakeKinect() {
  if (attached_) {
    umockdev_testbed_detach_ioctl(testbed_, cameraNode_.c_str(), nullptr);
    if (motorHandler_) umockdev_testbed_detach_ioctl(testbed_, motorNode_.c_str(), nullptr);
  }
  if (audioHandler_) umockdev_testbed_detach_ioctl(testbed_, audioNode_.c_str(), nullptr);
  std::lock_guard lock(mutex_);
  for (auto& u : isoPending_) releaseUrb(u);
  for (auto& q : done_) {
    for (auto& u : q) releaseUrb(u);
  }
  g_object_unref(cameraHandler_);
  if (motorHandler_) g_object_unref(motorHandler_);
  if (audioHandler_) g_object_unref(audioHandler_);
}

std::string FakeKinect::addDevice(const std::string& name, int devnum,
                                  const std::vector<std::uint8_t>& descriptors, const char* vid,
                                  const char* pid, const char* bcd, const char* speed,
                                  std::string& nodeOut) {
  char node[64];
  std::snprintf(node, sizeof node, "/dev/bus/usb/%03d/%03d", config_.bus, devnum);
  nodeOut = node;
  // sysfs attributes end with a newline, as the kernel writes them
  const std::string busnum = std::to_string(config_.bus) + "\n";
  const std::string dev = std::to_string(devnum) + "\n";
  const std::string major = "189:" + std::to_string((config_.bus - 1) * 128 + devnum - 1) + "\n";
  const std::string speedNl = std::string(speed) + "\n";
  char product[32];
  std::snprintf(product, sizeof product, "%x/%x/%x",
                static_cast<unsigned>(std::stoul(vid, nullptr, 16)),
                static_cast<unsigned>(std::stoul(pid, nullptr, 16)),
                static_cast<unsigned>(std::stoul(bcd, nullptr, 16)));
  char busProp[8], devProp[8];
  std::snprintf(busProp, sizeof busProp, "%03d", config_.bus);
  std::snprintf(devProp, sizeof devProp, "%03d", devnum);
  gchar* sys =
      umockdev_testbed_add_device(testbed_, "usb", name.c_str(), nullptr,
                                  // attributes
                                  "busnum", busnum.c_str(), "devnum", dev.c_str(), "speed",
                                  speedNl.c_str(), "idVendor", vid, "idProduct", pid, "bcdDevice",
                                  bcd, "bConfigurationValue", "1\n", "dev", major.c_str(), nullptr,
                                  // properties
                                  "DEVNAME", node, "DEVTYPE", "usb_device", "BUSNUM", busProp,
                                  "DEVNUM", devProp, "PRODUCT", product, nullptr);
  if (!sys) throw std::runtime_error("umockdev_testbed_add_device failed for " + name);
  auto bytes = descriptors;
  umockdev_testbed_set_attribute_binary(testbed_, sys, "descriptors", bytes.data(),
                                        static_cast<gint>(bytes.size()));
  const std::string sysPath = sys;
  g_free(sys);
  // The usbfs node: a regular file holding the descriptors (facts §7.2), served by the handler.
  gchar* root = umockdev_testbed_get_root_dir(testbed_);
  const std::filesystem::path path = std::filesystem::path(root) / std::string(node).substr(1);
  g_free(root);
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  return sysPath;
}

// ---- knobs ------------------------------------------------------------------------------------

std::vector<FakeKinect::Write> FakeKinect::registerWrites() const {
  std::lock_guard lock(mutex_);
  return writes_;
}
std::vector<std::uint16_t> FakeKinect::opcodes() const {
  std::lock_guard lock(mutex_);
  return opcodes_;
}
int FakeKinect::tilt() const {
  std::lock_guard lock(mutex_);
  return tilt_;
}
int FakeKinect::led() const {
  std::lock_guard lock(mutex_);
  return led_;
}
void FakeKinect::emptyReplies(int count) {
  std::lock_guard lock(mutex_);
  emptyReplies_ = count;
}
void FakeKinect::junkReplies(int count) {
  std::lock_guard lock(mutex_);
  junkReplies_ = count;
}
void FakeKinect::losePackets(int count) {
  std::lock_guard lock(mutex_);
  losePackets_ = count;
}
void FakeKinect::corruptNextMagic() {
  std::lock_guard lock(mutex_);
  corruptMagic_ = true;
}
void FakeKinect::stallFrames(bool stalled) {
  std::lock_guard lock(mutex_);
  stalled_ = stalled;
}
void FakeKinect::streamImage(std::shared_ptr<const std::vector<std::byte>> packed) {
  if (packed && packed->size() != kFrameBytes)
    throw std::invalid_argument("streamImage: a packed 640x480 11-bit frame has 422,400 bytes");
  std::lock_guard lock(mutex_);
  image_ = std::move(packed);
}
void FakeKinect::setAccel(std::int16_t x, std::int16_t y, std::int16_t z) {
  std::lock_guard lock(mutex_);
  accel_ = {x, y, z};
}
void FakeKinect::setKernelDriver(bool bound) {
  std::lock_guard lock(mutex_);
  kernelDriver_ = bound;
}
bool FakeKinect::kernelDriverBound() const {
  std::lock_guard lock(mutex_);
  return kernelDriver_;
}
void FakeKinect::setClaimBusy(bool busy) {
  std::lock_guard lock(mutex_);
  claimBusy_ = busy;
}
int FakeKinect::altSetting() const {
  std::lock_guard lock(mutex_);
  return altSetting_;
}
std::uint64_t FakeKinect::framesSent() const {
  std::lock_guard lock(mutex_);
  return framesSent_;
}
std::uint64_t FakeKinect::isoCompleted() const {
  std::lock_guard lock(mutex_);
  return isoCompleted_;
}
std::uint64_t FakeKinect::isoRefused() const {
  std::lock_guard lock(mutex_);
  return isoRefused_;
}

void FakeKinect::corruptNextFlag(std::uint8_t flag) {
  std::lock_guard lock(mutex_);
  corruptFlag_ = flag;
}
void FakeKinect::failPackets(int count) {
  std::lock_guard lock(mutex_);
  failPackets_ = count;
}
void FakeKinect::refuseIsoSubmits(int count, int err) {
  std::lock_guard lock(mutex_);
  refuseSubmits_ = count;
  refuseErrno_ = err;
}
void FakeKinect::holdCancels(bool hold) {
  std::lock_guard lock(mutex_);
  holdCancels_ = hold;
  if (hold) return;
  while (!cancelHeld_.empty()) {
    done_[kCamera].push_back(cancelHeld_.front());
    cancelHeld_.pop_front();
  }
}
std::size_t FakeKinect::heldCancels() const {
  std::lock_guard lock(mutex_);
  return cancelHeld_.size();
}
std::uint64_t FakeKinect::framesDamaged() const {
  std::lock_guard lock(mutex_);
  return framesDamaged_;
}
std::string FakeKinect::serial() const {
  std::lock_guard lock(mutex_);
  return config_.serial;
}
void FakeKinect::setSerial(std::string serial) {
  std::lock_guard lock(mutex_);
  config_.serial = std::move(serial);
}

void FakeKinect::damage() {
  if (lastDamaged_ == frame_) return;
  lastDamaged_ = frame_;
  ++framesDamaged_;
}

void FakeKinect::completeWith(Urb& u, int status) {
  auto* urb = urbOf(u.urb);
  urb->status = status;
  urb->actual_length = 0;
  for (int i = 0; i < urb->number_of_packets; ++i) {
    urb->iso_frame_desc[i].actual_length = 0;
    urb->iso_frame_desc[i].status = static_cast<unsigned>(status);
  }
}

void FakeKinect::releaseBandwidth() {
  if (reserved_) {
    config_.sharedBus->reserved -= kIsoReserve;
    reserved_ = false;
  }
}

void FakeKinect::unplug() {
  std::lock_guard lock(mutex_);
  unplugged_ = true;
  // facts §7.2: in-flight iso URBs come back with -ESHUTDOWN (libusb: TRANSFER_NO_DEVICE).
  // A cancel still pending in the kernel also ends with the device.
  for (auto* queue : {&cancelHeld_, &isoPending_}) {
    while (!queue->empty()) {
      Urb u = queue->front();
      queue->pop_front();
      completeWith(u, -ESHUTDOWN);
      done_[kCamera].push_back(u);
    }
  }
  releaseBandwidth();
  pendingReply_.clear();
}

void FakeKinect::replug() {
  std::lock_guard lock(mutex_);
  if (unplugged_) ++generation_;
  unplugged_ = false;
  regs_.fill(0);
  pendingReply_.clear();
  slot_ = 0;
  packetIndex_ = 0;
}

// ---- ioctl handling ---------------------------------------------------------------------------

int FakeKinect::onCameraIoctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, void* self) {
  return static_cast<FakeKinect*>(self)->handle(kCamera, client) ? TRUE : FALSE;
}
int FakeKinect::onMotorIoctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, void* self) {
  return static_cast<FakeKinect*>(self)->handle(kMotor, client) ? TRUE : FALSE;
}
int FakeKinect::onAudioIoctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, void* self) {
  return static_cast<FakeKinect*>(self)->handle(kAudio, client) ? TRUE : FALSE;
}

bool FakeKinect::handle(int dev, UMockdevIoctlClient* client) {
  const bool camera = dev == kCamera;
  const gulong req = umockdev_ioctl_client_get_request(client);
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  bool gone, driver, busy;
  {
    std::lock_guard lock(mutex_);
    gone = clientGone(client);
    driver = camera && kernelDriver_;
    busy = camera && claimBusy_;
  }
  switch (req) {
    case USBDEVFS_SUBMITURB:
      submit(dev, client);
      return true;
    case USBDEVFS_REAPURB:
    case USBDEVFS_REAPURBNDELAY:
      reap(dev, client);
      return true;
    case USBDEVFS_DISCARDURB:
      discard(dev, client);
      return true;
    case USBDEVFS_GET_CAPABILITIES: {
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(std::uint32_t), nullptr);
      const std::uint32_t caps = 0;
      std::memcpy(d->data, &caps, sizeof caps);
      umockdev_ioctl_client_complete(client, 0, 0);
      g_object_unref(d);
      return true;
    }
    case USBDEVFS_GETDRIVER: {
      if (!driver) {
        umockdev_ioctl_client_complete(client, -1, ENODATA);  // no kernel driver bound
        return true;
      }
      UMockdevIoctlData* d =
          umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_getdriver), nullptr);
      std::strcpy(reinterpret_cast<usbdevfs_getdriver*>(d->data)->driver, "gspca_kinect");
      umockdev_ioctl_client_complete(client, 0, 0);
      g_object_unref(d);
      return true;
    }
    case USBDEVFS_IOCTL: {  // detach (DISCONNECT) / re-attach (CONNECT) the kernel driver
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_ioctl), nullptr);
      const int code = reinterpret_cast<usbdevfs_ioctl*>(d->data)->ioctl_code;
      {
        std::lock_guard lock(mutex_);
        if (code == static_cast<int>(USBDEVFS_DISCONNECT)) kernelDriver_ = false;
        if (code == static_cast<int>(USBDEVFS_CONNECT)) kernelDriver_ = true;
      }
      umockdev_ioctl_client_complete(client, 0, 0);
      g_object_unref(d);
      return true;
    }
    case USBDEVFS_SETINTERFACE: {
      UMockdevIoctlData* d =
          umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_setinterface), nullptr);
      {
        std::lock_guard lock(mutex_);
        altSetting_ =
            static_cast<int>(reinterpret_cast<usbdevfs_setinterface*>(d->data)->altsetting);
      }
      umockdev_ioctl_client_complete(client, gone ? -1 : 0, gone ? ENODEV : 0);
      g_object_unref(d);
      return true;
    }
    case USBDEVFS_CLAIMINTERFACE:
      if (driver || busy) {
        umockdev_ioctl_client_complete(client, -1, EBUSY);
        return true;
      }
      [[fallthrough]];
    case USBDEVFS_RELEASEINTERFACE:
    case USBDEVFS_RESET:
    case USBDEVFS_CLEAR_HALT:
    case USBDEVFS_RESETEP:
      if (gone) {
        umockdev_ioctl_client_complete(client, -1, ENODEV);
      } else {
        umockdev_ioctl_client_complete(client, 0, 0);
      }
      return true;
    default:
      umockdev_ioctl_client_complete(client, -1, ENOTTY);
      return true;
  }
}

// Like the kernel's usbfs: a file opened before an unplug answers ENODEV for good, even once the
// device is back; the generation a client first showed up in is kept on the client object.
bool FakeKinect::clientGone(UMockdevIoctlClient* client) {
  static const char* const kKey = "tandem-fake-kinect-generation";
  void* tag = g_object_get_data(G_OBJECT(client), kKey);
  if (!tag) {
    g_object_set_data(G_OBJECT(client), kKey, GINT_TO_POINTER(generation_ + 1));
    return unplugged_;
  }
  return unplugged_ || GPOINTER_TO_INT(tag) - 1 != generation_;
}

void FakeKinect::releaseUrb(Urb& u) {
  if (u.buffer) g_object_unref(u.buffer);
  if (u.urb) g_object_unref(u.urb);
  u.buffer = nullptr;
  u.urb = nullptr;
}

void FakeKinect::submit(int dev, UMockdevIoctlClient* client) {
  const bool camera = dev == kCamera;
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  gulong raw = 0;
  std::memcpy(&raw, arg->data, sizeof raw);
  UMockdevIoctlData* urbData = umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_urb), nullptr);
  usbdevfs_urb head;
  std::memcpy(&head, urbData->data, sizeof head);
  if (head.type == USBDEVFS_URB_TYPE_ISO) {
    // facts §7.2: map the URB again with its trailing iso packet descriptors.
    g_object_unref(urbData);
    umockdev_ioctl_data_reload(arg, nullptr);
    std::memcpy(arg->data, &raw, sizeof raw);
    urbData = umockdev_ioctl_data_resolve(
        arg, 0,
        sizeof(usbdevfs_urb) +
            static_cast<std::size_t>(head.number_of_packets) * sizeof(usbdevfs_iso_packet_desc),
        nullptr);
  }
  UMockdevIoctlData* buffer =
      umockdev_ioctl_data_resolve(urbData, offsetof(usbdevfs_urb, buffer),
                                  static_cast<std::size_t>(head.buffer_length), nullptr);
  Urb u{client, urbData, buffer};

  std::lock_guard lock(mutex_);
  if (clientGone(client)) {
    releaseUrb(u);
    umockdev_ioctl_client_complete(client, -1, ENODEV);
    return;
  }
  if (head.type == USBDEVFS_URB_TYPE_ISO) {
    if (!camera || head.endpoint != 0x82) {
      releaseUrb(u);
      umockdev_ioctl_client_complete(client, -1, EINVAL);
      return;
    }
    if (refuseSubmits_ > 0) {
      --refuseSubmits_;
      ++isoRefused_;
      releaseUrb(u);
      umockdev_ioctl_client_complete(client, -1, refuseErrno_);
      return;
    }
    if (!reserved_) {
      if (config_.sharedBus->reserved + kIsoReserve > config_.sharedBus->budget) {
        ++isoRefused_;
        releaseUrb(u);
        umockdev_ioctl_client_complete(client, -1, ENOSPC);  // the kernel's bandwidth refusal
        return;
      }
      config_.sharedBus->reserved += kIsoReserve;
      reserved_ = true;
    }
    if (isoPending_.empty()) nextIsoDue_ = std::max(nextIsoDue_, Clock::now());
    isoPending_.push_back(u);
    umockdev_ioctl_client_complete(client, 0, 0);
    return;
  }
  if (head.type != USBDEVFS_URB_TYPE_CONTROL) {
    releaseUrb(u);
    umockdev_ioctl_client_complete(client, -1, EINVAL);
    return;
  }
  control(dev, u);
  done_[dev].push_back(u);
  umockdev_ioctl_client_complete(client, 0, 0);
}

void FakeKinect::reap(int dev, UMockdevIoctlClient* client) {
  const bool camera = dev == kCamera;
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  Urb u{nullptr, nullptr, nullptr};
  {
    std::lock_guard lock(mutex_);
    auto& done = done_[dev];
    auto it = std::find_if(done.begin(), done.end(),
                           [client](const Urb& x) { return x.client == client; });
    if (it != done.end()) {
      u = *it;
      done.erase(it);
    } else if (camera && !isoPending_.empty() && isoPending_.front().client == client) {
      const auto now = Clock::now();
      if (now >= nextIsoDue_) {
        u = isoPending_.front();
        isoPending_.pop_front();
        // The stream's last URB done: its bandwidth is free, as when the last is discarded. A
        // stop's cancel can race with the last completion (the URB reaped before its discard,
        // which then finds nothing).
        if (isoPending_.empty()) releaseBandwidth();
        fillIso(u);
        ++isoCompleted_;
        const auto n = urbOf(u.urb)->number_of_packets;
        nextIsoDue_ = std::max(nextIsoDue_ + n * kMicroframe, now - std::chrono::milliseconds(20));
      }
    }
  }
  if (!u.urb) {
    umockdev_ioctl_client_complete(client, -1, EAGAIN);
    return;
  }
  UMockdevIoctlData* var = umockdev_ioctl_data_resolve(arg, 0, sizeof(void*), nullptr);
  umockdev_ioctl_data_set_ptr(var, 0, u.urb);
  umockdev_ioctl_client_complete(client, 0, 0);
  g_object_unref(var);
  releaseUrb(u);
}

void FakeKinect::discard(int dev, UMockdevIoctlClient* client) {
  const bool camera = dev == kCamera;
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  gulong addr = 0;
  std::memcpy(&addr, arg->data, sizeof addr);
  std::lock_guard lock(mutex_);
  auto it = std::find_if(isoPending_.begin(), isoPending_.end(), [&](const Urb& x) {
    return x.client == client && x.urb->client_addr == addr;
  });
  if (!camera || it == isoPending_.end()) {
    umockdev_ioctl_client_complete(client, -1, EINVAL);
    return;
  }
  Urb u = *it;
  isoPending_.erase(it);
  completeWith(u, -ENOENT);
  (holdCancels_ ? cancelHeld_ : done_[kCamera]).push_back(u);
  if (isoPending_.empty()) releaseBandwidth();
  umockdev_ioctl_client_complete(client, 0, 0);
}

void FakeKinect::control(int dev, Urb& u) {
  const bool camera = dev == kCamera;
  auto* urb = urbOf(u.urb);
  std::uint8_t* buf = u.buffer->data;
  const std::uint8_t type = buf[0];
  const std::uint8_t request = buf[1];
  const std::uint16_t value = le16(buf + 2);
  const std::uint16_t length = le16(buf + 6);
  std::uint8_t* data = buf + 8;
  std::vector<std::uint8_t> in;  // device-to-host answer
  bool stall = false;
  if (type == 0x80 && request == 6) {  // GET_DESCRIPTOR
    const int dtype = value >> 8;
    const int index = value & 0xFF;
    if (dtype == 3) {
      if (index == 0)
        in = {4, 3, 0x09, 0x04};
      else if (index == 1)
        in = stringDescriptor(camera          ? "Xbox NUI Camera"
                              : dev == kAudio ? "Xbox NUI Audio"
                                              : "Xbox NUI Motor");
      else if (index == 2)
        in = stringDescriptor("Microsoft");
      else if (index == 3 && camera)
        in = stringDescriptor(config_.serial);
      else if (index == 3 && dev == kAudio)
        in = stringDescriptor(config_.audioSerial);
      else
        stall = true;
    } else if (dtype == 1) {
      in = camera          ? cameraDescriptors(config_.productId, config_.bcdDevice)
           : dev == kAudio ? audioDescriptors()
                           : motorDescriptors();
      in.resize(18);
    } else {
      stall = true;
    }
  } else if (camera && type == 0x40 && request == 0) {
    cameraCommand(data, length);
  } else if (camera && type == 0xC0 && request == 0) {
    if (emptyReplies_ > 0) {
      --emptyReplies_;
    } else if (junkReplies_ > 0) {
      --junkReplies_;
      in.assign(512, 0xA5);
    } else {
      in = pendingReply_;
      pendingReply_.clear();
    }
  } else if (dev == kMotor && type == 0xC0 && request == 0x32) {  // tilt state, facts §5.1
    in = {0, 0};
    for (auto a : accel_) {
      in.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(a) >> 8));
      in.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(a) & 0xFF));
    }
    in.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(tilt_)));
    in.push_back(0);
  } else if (dev == kMotor && type == 0x40 && request == 0x31) {
    tilt_ = static_cast<std::int16_t>(value);
  } else if (dev == kMotor && type == 0x40 && request == 0x06) {
    led_ = value;
  } else {
    stall = true;
  }
  urb->status = stall ? -EPIPE : 0;
  if (type & 0x80) {
    const std::size_t n = std::min<std::size_t>(in.size(), length);
    if (n > 0) std::memcpy(data, in.data(), n);
    urb->actual_length = static_cast<int>(n);
  } else {
    urb->actual_length = length;
  }
}

void FakeKinect::cameraCommand(const std::uint8_t* data, std::size_t len) {
  pendingReply_.clear();
  if (len < 8 || data[0] != 'G' || data[1] != 'M') return;  // no reply: host times out
  const std::size_t words = le16(data + 2);
  const std::uint16_t opcode = le16(data + 4);
  const std::uint16_t tag = le16(data + 6);
  if (8 + 2 * words > len) return;
  const std::uint8_t* p = data + 8;
  opcodes_.push_back(opcode);
  std::vector<std::uint8_t> payload;
  putLe16(payload, 0);  // status: ACK
  if (opcode == 0x03 && words >= 2) {
    const std::uint16_t reg = le16(p);
    const std::uint16_t v = le16(p + 2);
    regs_[reg & 0x3FF] = v;
    writes_.push_back({reg, v});
    if (reg == 0x06 && v == 2) {  // stream on: start at a frame boundary
      slot_ = 0;
      packetIndex_ = 0;
    }
  } else if (opcode == 0x02 && words >= 1) {
    putLe16(payload, regs_[le16(p) & 0x3FF]);
  } else if (opcode == 0x04) {
    payload.resize(322, 0);
    const float zp[4] = {7.5f, 2.3f, 120.0f, 0.1042f};  // facts §4.1 typical values
    std::memcpy(payload.data() + 94, zp, sizeof zp);
  } else if (opcode == 0x16 && words >= 1) {
    const std::uint16_t param = le16(p);
    if (param == 0x00)
      putLe16(payload, config_.constShift);
    else if (param == 0x40)
      payload.resize(118, 0);
    else if (param == 0x41)
      payload.resize(8, 0);
  }
  pendingReply_ = {'R', 'B'};
  putLe16(pendingReply_, static_cast<std::uint16_t>(payload.size() / 2));
  putLe16(pendingReply_, opcode);
  putLe16(pendingReply_, tag);
  pendingReply_.insert(pendingReply_.end(), payload.begin(), payload.end());
}

void FakeKinect::fillIso(Urb& u) {
  auto* urb = urbOf(u.urb);
  std::uint8_t* buf = u.buffer->data;
  std::size_t offset = 0;
  int total = 0;
  const bool streaming =
      regs_[0x06] == 2 && regs_[0x12] == 3 && regs_[0x13] == 1 && regs_[0x14] == 30;
  for (int i = 0; i < urb->number_of_packets; ++i) {
    auto& d = urb->iso_frame_desc[i];
    std::size_t len = 0;
    const bool dataSlot = streaming && !stalled_ && packetIndex_ < kPackets && slot_ % 11 != 10;
    if (dataSlot && (losePackets_ > 0 || failPackets_ > 0)) {
      d.status = 0;
      if (losePackets_ > 0) {
        --losePackets_;
      } else {
        --failPackets_;
        d.status = static_cast<unsigned>(-EPROTO);  // the host saw it go wrong (libusb: ERROR)
      }
      damage();
      ++seq_;
      if (++packetIndex_ == kPackets) ++framesSent_;
      d.actual_length = 0;
      offset += d.length;
      if (++slot_ == kSlotsPerFrame) {
        slot_ = 0;
        packetIndex_ = 0;
        ++frame_;
      }
      continue;
    } else if (dataSlot) {
      if (packetIndex_ == 0) sending_ = image_;  // a frame is sent whole from one image
      const auto& frame = sending_ ? *sending_ : packedFrames_[frame_ % kPatternFrames];
      const std::size_t begin = packetIndex_ * kPayload;
      const std::size_t n = packetIndex_ + 1 == kPackets ? kFrameBytes - begin : kPayload;
      const std::uint8_t flag = packetIndex_ == 0              ? 0x71
                                : packetIndex_ + 1 == kPackets ? 0x75
                                                               : 0x72;
      const auto pkt = makePacket(flag, seq_, static_cast<std::uint32_t>(frame_ * 2000000u),
                                  std::span(frame).subspan(begin, n));
      len = std::min<std::size_t>(pkt.size(), d.length);
      std::memcpy(buf + offset, pkt.data(), len);
      if (corruptMagic_) {
        buf[offset] = 'X';
        corruptMagic_ = false;
        damage();
      }
      if (corruptFlag_ >= 0 && corruptFlag_ != flag) {
        buf[offset + 3] = static_cast<std::uint8_t>(corruptFlag_);
        corruptFlag_ = -1;
        damage();
      }
      ++seq_;
      if (++packetIndex_ == kPackets) ++framesSent_;
    }
    d.actual_length = static_cast<unsigned>(len);
    d.status = 0;
    total += static_cast<int>(len);
    offset += d.length;
    if (++slot_ == kSlotsPerFrame) {
      slot_ = 0;
      packetIndex_ = 0;
      ++frame_;
    }
  }
  urb->status = 0;
  urb->actual_length = total;
  urb->error_count = 0;
}

}  // namespace tandem::kinect::test
