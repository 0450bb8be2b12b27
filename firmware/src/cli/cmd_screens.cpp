// `tandem screens --out DIR [--size WxH] [--palette default|colour-blind] [--expert beside|ghost]
// [--view three-quarter|front]`:
// renders every kiosk screen with sample states to PNG files (SPEC §10), off-screen, for the
// README, for technicians and for review. The session screen is also written in the other expert
// style and in the colour-blind palette.
// `tandem screens --kms [--device PATH] [--connector NAME] [--seconds N]` shows them instead on the
// attached screen, N seconds each, so that a technician can check the screen and its mode.

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/sample_screens.hpp"
#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/number.hpp"

namespace tandem::cli {
namespace {

Result<display::Size> parseSize(std::string_view text) {
  const auto x = text.find('x');
  display::Size s;
  const auto num = [](std::string_view t, int& v) {
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && p == t.data() + t.size();
  };
  if (x == std::string_view::npos || !num(text.substr(0, x), s.width) ||
      !num(text.substr(x + 1), s.height) || s.width < 64 || s.height < 64 || s.width > 7680 ||
      s.height > 4320) {
    return fail(ErrorCode::InvalidArgument,
                "--size: '" + std::string(text) + "' is not WIDTHxHEIGHT (64..7680 x 64..4320)");
  }
  return s;
}

}  // namespace

int runScreens(std::span<const std::string_view> argv) {
  CommandLine line("screens", "Every kiosk screen with sample states: to PNG, or on the screen.");
  std::optional<std::string> out, sizeText, paletteText, expertText, viewText, device, connector,
      seconds;
  bool kms = false;
  line.value("out", "DIR", out, "write the screens as PNG files into DIR")
      .value("size", "WxH", sizeText,
             "the frame size (default 1280x720); with --kms the mode (default: preferred)")
      .value("palette", "default|colour-blind", paletteText, "the limb colours (default default)")
      .value("expert", "beside|ghost", expertText, "how the expert is drawn (default beside)")
      .value("view", "three-quarter|front", viewText,
             "how the session's skeletons are seen (default three-quarter)")
      .flag("kms", kms, "show them on the attached screen instead, page-flipped on vsync")
      .value("device", "PATH", device,
             "--kms: the DRM device (default: the first that has a screen)")
      .value("connector", "NAME", connector, "--kms: the connector (default: the first connected)")
      .value("seconds", "N", seconds, "--kms: seconds each screen is shown (default 3)")
      .notes(
          "The session screen is also written in the other expert style and in the other "
          "palette.");
  if (auto exit = line.parse(argv)) return *exit;
  const auto usage = [&](const std::string& why) { return line.usageError(why); };
  if (!out && !kms) return usage("--out DIR (or --kms) is required");
  auto size = parseSize(sizeText.value_or("1280x720"));
  if (!size) return usage(size.error().message);
  display::RendererOptions options;
  const std::string palette = paletteText.value_or("default");
  if (palette == "colour-blind")
    options.palette = Palette::ColourBlindSafe;
  else if (palette != "default")
    return usage("--palette is default or colour-blind");
  const std::string expert = expertText.value_or("beside");
  if (expert == "ghost")
    options.expertStyle = display::ExpertStyle::Ghost;
  else if (expert != "beside")
    return usage("--expert is beside or ghost");
  const std::string view = viewText.value_or("three-quarter");
  if (view == "front")
    options.view = display::SkeletonView::Front;
  else if (view != "three-quarter")
    return usage("--view is three-quarter or front");
  if (kms) {
    display::KmsConfig config;
    config.device = device.value_or("");
    config.connector = connector.value_or("");
    if (sizeText) config.mode = *size;
    auto each = parseNumber(seconds.value_or("3"), "--seconds");
    if (!each || *each <= 0 || *each > 3600)
      return usage("--seconds is a number of seconds, 0 to 3600");
    if (auto shown = app::showSampleScreens(config, options, *each); !shown) {
      std::fprintf(stderr, "tandem screens: %s\n", shown.error().message.c_str());
      return kExitFailure;
    }
    return kExitOk;
  }

  std::error_code ec;
  std::filesystem::create_directories(*out, ec);
  if (ec) {
    std::fprintf(stderr, "tandem screens: cannot create %s: %s\n", out->c_str(),
                 ec.message().c_str());
    return kExitFailure;
  }
  if (auto written = app::writeSampleScreens(*out, *size, options); !written) {
    std::fprintf(stderr, "tandem screens: %s\n", written.error().message.c_str());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace tandem::cli
