#pragma once
// Reads a PNG back for a test through libpng's simplified API, converted to `format` (for
// example PNG_FORMAT_RGBA, or PNG_FORMAT_LINEAR_Y for 16-bit grey). Empty when the file cannot
// be read. Sample is the type of one channel value of that format (std::uint8_t, std::uint16_t).

#include <png.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace tandem::test {

struct PngPixels {
  int width = 0, height = 0;
};

template <class Sample>
std::vector<Sample> readPng(const std::string& path, std::uint32_t format, PngPixels& size) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return {};
  image.format = format;
  std::vector<Sample> out(PNG_IMAGE_SIZE(image) / sizeof(Sample));
  if (!png_image_finish_read(&image, nullptr, out.data(), 0, nullptr)) return {};
  size = {static_cast<int>(image.width), static_cast<int>(image.height)};
  return out;
}

}  // namespace tandem::test
