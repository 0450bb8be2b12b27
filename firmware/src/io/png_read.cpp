#include "io/png_read.hpp"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>

namespace tandem::io {

Result<void> readPngGray16(const std::string& path, Gray16Image& out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return fail(ErrorCode::NotFound, "cannot read " + path + ": " + std::strerror(errno));
  unsigned char sig[8] = {};
  if (std::fread(sig, 1, 8, f) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    std::fclose(f);
    return fail(ErrorCode::BadInput, path + ": not a PNG file");
  }
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return fail(ErrorCode::Io, "libpng could not start for " + path);
  }
  // libpng reports errors by longjmp; nothing with a destructor lives between here and there.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return fail(ErrorCode::BadInput, path + ": corrupt PNG");
  }
  png_init_io(png, f);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const auto w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  const int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
  if (type != PNG_COLOR_TYPE_GRAY || depth != 16 || w == 0 || h == 0 || w > 4096 || h > 4096) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(f);
    return fail(ErrorCode::BadInput,
                path + ": expected a 16-bit grey PNG (depth in mm) of at most 4096x4096, got " +
                    std::to_string(w) + "x" + std::to_string(h) + " with " + std::to_string(depth) +
                    "-bit colour type " + std::to_string(type));
  }
  if (png_get_interlace_type(png, info) != PNG_INTERLACE_NONE) png_set_interlace_handling(png);
  png_set_swap(png);  // network order to host (little-endian)
  png_read_update_info(png, info);
  out.width = static_cast<int>(w);
  out.height = static_cast<int>(h);
  out.pixels.resize(static_cast<std::size_t>(w) * h);
  const int passes = png_set_interlace_handling(png);
  for (int pass = 0; pass < passes; ++pass)
    for (png_uint_32 y = 0; y < h; ++y)
      png_read_row(png,
                   reinterpret_cast<png_bytep>(out.pixels.data() + static_cast<std::size_t>(y) * w),
                   nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(f);
  return {};
}

}  // namespace tandem::io
