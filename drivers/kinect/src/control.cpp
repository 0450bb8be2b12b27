#include "control.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <optional>
#include <thread>

namespace tandem::kinect::detail {

Result<std::size_t> CameraControl::command(Opcode op, std::span<const std::uint16_t> words,
                                           std::span<std::byte> payloadOut) {
  if (!h_) return fail(ErrorCode::Disconnected, "the Kinect at " + bus_ + " is not open");
  std::array<std::byte, kMaxCommandBytes> cmd{};
  const std::size_t len = encodeCommand(cmd, op, tag_, words);
  if (len == 0) return fail(ErrorCode::InvalidArgument, "Kinect command too long");
  const std::uint16_t tag = tag_++;
  const unsigned timeout = timeoutMs(timeout_);
  int rc = libusb_control_transfer(h_, kRequestTypeOut, 0, 0, 0,
                                   reinterpret_cast<unsigned char*>(cmd.data()),
                                   static_cast<std::uint16_t>(len), timeout);
  if (rc < 0) return std::unexpected(usbFailure(rc, bus_));
  if (static_cast<std::size_t>(rc) != len) return fail(ErrorCode::Io, "Kinect command cut short");
  // facts §2.1: read until the reply is neither empty nor 512 bytes of junk; finite deadline.
  const auto deadline = monotonicNow() + timeout_;
  std::array<std::byte, kReplyBufferBytes> reply{};
  for (;;) {
    rc = libusb_control_transfer(h_, kRequestTypeIn, 0, 0, 0,
                                 reinterpret_cast<unsigned char*>(reply.data()),
                                 static_cast<std::uint16_t>(reply.size()), timeout);
    if (rc < 0) return std::unexpected(usbFailure(rc, bus_));
    const auto check = checkReply(std::span(reply).first(static_cast<std::size_t>(rc)), op, tag);
    if (check.status == ReplyStatus::Ok) {
      const std::size_t n = std::min(check.payload.size(), payloadOut.size());
      std::copy_n(check.payload.begin(), n, payloadOut.begin());
      return check.payload.size();
    }
    if (check.status != ReplyStatus::NotReady) {
      return fail(ErrorCode::Io,
                  std::string("Kinect at ") + bus_ + ": " + replyStatusName(check.status));
    }
    if (monotonicNow() > deadline) {
      char opName[8];
      std::snprintf(opName, sizeof opName, "0x%02x", static_cast<unsigned>(op));
      return fail(ErrorCode::Timeout,
                  "the Kinect at " + bus_ + " gave no reply to command " + opName);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

Result<void> CameraControl::writeRegister(std::uint16_t reg, std::uint16_t value) {
  const std::array<std::uint16_t, 2> words = {reg, value};
  std::array<std::byte, 2> status{};
  auto r = command(Opcode::SetParam, words, status);
  if (!r) return std::unexpected(r.error());
  if (*r != 2) return fail(ErrorCode::Io, "unexpected register write reply from " + bus_);
  return {};
}

Result<std::uint16_t> CameraControl::readRegister(std::uint16_t reg) {
  const std::array<std::uint16_t, 1> words = {reg};
  std::array<std::byte, 4> payload{};
  auto r = command(Opcode::GetParam, words, payload);
  if (!r) return std::unexpected(r.error());
  if (*r != 4) return fail(ErrorCode::Io, "unexpected register read reply from " + bus_);
  return static_cast<std::uint16_t>(std::to_integer<unsigned>(payload[2]) |
                                    (std::to_integer<unsigned>(payload[3]) << 8));
}

CameraControl::DepthParameters CameraControl::readDepthParameters() {
  std::array<std::byte, kReplyBufferBytes> payload{};
  const std::array<std::uint16_t, 5> fixedArgs{};  // 10 zero bytes, facts §2.4
  auto fixed = command(Opcode::GetFixedParams, fixedArgs, payload);
  std::optional<ZeroPlaneParams> zp;
  if (fixed) zp = parseFixedParams(std::span(payload).first(std::min(*fixed, payload.size())));
  const std::array<std::uint16_t, 5> shiftArgs = {0x00, 0, 1, 30, 0};  // param 0, VGA, 30 fps
  auto shift = command(Opcode::AlgorithmParams, shiftArgs, payload);
  std::optional<std::uint16_t> cs;
  if (shift) cs = parseConstShift(std::span(payload).first(std::min(*shift, payload.size())));
  DepthParameters p;
  p.fallback = !zp || !cs;
  if (!p.fallback) {
    p.zeroPlane = *zp;
    p.zeroPlane.constShift = *cs;
  }
  return p;
}

}  // namespace tandem::kinect::detail
