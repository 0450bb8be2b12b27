#pragma once
// SHA-256 (FIPS 180-4) of bytes, for the routine file's checksum and content hash. Our own, as
// core takes no libraries; checked against the FIPS 180-4 example vectors.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace tandem {

class Sha256 {
 public:
  using Digest = std::array<std::uint8_t, 32>;

  Sha256() noexcept;
  void update(std::span<const std::byte> data) noexcept;
  void update(std::string_view text) noexcept;
  Digest finish() noexcept;  // the object is spent afterwards

 private:
  void block(const std::uint8_t* p) noexcept;
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t totalBytes_ = 0;
};

std::string toHex(const Sha256::Digest& d);

}  // namespace tandem
