#include "io/depth_frames.hpp"

#include <algorithm>

namespace tandem::io {

namespace {

namespace fs = std::filesystem;

bool isFrameFile(const fs::path& p) {
  const std::string n = p.filename().string();
  if (n.size() < 5 || n.substr(n.size() - 4) != ".png") return false;
  return std::all_of(n.begin(), n.end() - 4, [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

Result<std::vector<fs::path>> listDepthFrames(const std::string& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && isFrameFile(e.path())) files.push_back(e.path());
  if (ec) return fail(ErrorCode::BadInput, "cannot list " + dir + ": " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace tandem::io
