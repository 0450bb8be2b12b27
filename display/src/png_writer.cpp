#include "display/png_writer.hpp"

#include <png.h>

#include <cstring>

namespace tandem::display {
namespace {

Result<void> write(const std::string& path, Size size, png_uint_32 format,
                   std::size_t samplesPerPixel, std::size_t have, const void* pixels, bool fast) {
  const auto need = static_cast<std::size_t>(size.width) * static_cast<std::size_t>(size.height) *
                    samplesPerPixel;
  if (size.width <= 0 || size.height <= 0 || have != need) {
    return fail(ErrorCode::InvalidArgument, "cannot write " + path + ": " + std::to_string(have) +
                                                " samples for a " + std::to_string(size.width) +
                                                "x" + std::to_string(size.height) + " image (" +
                                                std::to_string(need) + " expected)");
  }
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(size.width);
  image.height = static_cast<png_uint_32>(size.height);
  image.format = format;
  // Sequences of depth frames favour speed (filtering off, zlib level 3) over size.
  if (fast) image.flags |= PNG_IMAGE_FLAG_FAST;
  // convert_to_8bit 0: 16-bit samples are written as they are (with a linear gAMA).
  if (!png_image_write_to_file(&image, path.c_str(), 0, pixels, 0, nullptr)) {
    return fail(ErrorCode::Io, "cannot write " + path + ": " + image.message);
  }
  return {};
}

}  // namespace

Result<void> writePng(const std::string& path, Size size, std::span<const std::uint8_t> rgba) {
  return write(path, size, PNG_FORMAT_RGBA, 4, rgba.size(), rgba.data(), false);
}

Result<void> writePngRgb8(const std::string& path, Size size, std::span<const std::uint8_t> rgb) {
  return write(path, size, PNG_FORMAT_RGB, 3, rgb.size(), rgb.data(), true);
}

Result<void> writePngGray16(const std::string& path, Size size,
                            std::span<const std::uint16_t> grey) {
  return write(path, size, PNG_FORMAT_LINEAR_Y, 1, grey.size(), grey.data(), true);
}

}  // namespace tandem::display
