// The one PNG writer (display/png_writer.hpp): what it writes reads back exactly, 16-bit samples
// included, and a buffer that does not match the size is refused with the file's name.

#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>
#include <vector>

#include "display/png_writer.hpp"
#include "png_read.hpp"

namespace tandem::display {
namespace {

std::vector<std::uint16_t> readGray16(const std::string& path, Size& size) {
  test::PngPixels px;
  auto grey = test::readPng<std::uint16_t>(path, PNG_FORMAT_LINEAR_Y, px);
  size = {px.width, px.height};
  return grey;
}

TEST(PngWriter, Gray16ReadsBackExactly) {
  const auto path = (std::filesystem::temp_directory_path() / "tandem-png-gray16.png").string();
  constexpr Size kSize{37, 5};
  std::vector<std::uint16_t> mm(static_cast<std::size_t>(kSize.width * kSize.height));
  for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<std::uint16_t>(i * 1777 % 65536);
  mm[0] = 0;
  mm[1] = 65535;
  ASSERT_TRUE(writePngGray16(path, kSize, mm));
  // The samples as stored, read without any gamma transform.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  png_structp rd = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(rd);
  png_init_io(rd, f);
  png_read_info(rd, info);
  EXPECT_EQ(png_get_bit_depth(rd, info), 16);
  EXPECT_EQ(png_get_color_type(rd, info), PNG_COLOR_TYPE_GRAY);
  png_set_swap(rd);
  std::vector<std::uint16_t> back(mm.size());
  for (int y = 0; y < kSize.height; ++y) {
    png_read_row(rd, reinterpret_cast<png_bytep>(back.data() + y * kSize.width), nullptr);
  }
  png_destroy_read_struct(&rd, &info, nullptr);
  std::fclose(f);
  EXPECT_EQ(back, mm);
  Size size{};
  EXPECT_EQ(readGray16(path, size), mm);
  EXPECT_EQ(size, kSize);
  std::filesystem::remove(path);
}

TEST(PngWriter, RefusesABufferThatDoesNotMatchTheSize) {
  const std::vector<std::uint8_t> rgb(10 * 10 * 3 - 1);
  auto r = writePngRgb8("/tmp/never-written.png", {10, 10}, rgb);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find("/tmp/never-written.png"), std::string::npos)
      << r.error().message;
  EXPECT_FALSE(std::filesystem::exists("/tmp/never-written.png"));
}

TEST(PngWriter, NamesAPathItCannotWrite) {
  const std::vector<std::uint8_t> rgba(4 * 4 * 4);
  auto r = writePng("/nonexistent/dir/x.png", {4, 4}, rgba);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Io);
  EXPECT_NE(r.error().message.find("/nonexistent/dir/x.png"), std::string::npos)
      << r.error().message;
}

}  // namespace
}  // namespace tandem::display
