// `tandem screens --out DIR [--size WxH] [--palette default|colour-blind] [--expert beside|ghost]
// [--view three-quarter|front]`:
// renders every kiosk screen with sample states to PNG files (SPEC §10), off-screen, for the
// README, for technicians and for review. The session screen is also written in the other expert
// style and in the colour-blind palette.
// `tandem screens --kms [--device PATH] [--connector NAME] [--seconds N]` shows them instead on the
// attached screen, N seconds each, so that a technician can check the screen and its mode.

#include <poll.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/number.hpp"
#include "display/kms_backend.hpp"
#include "display/offscreen_backend.hpp"
#include "display/renderer.hpp"
#include "display/samples.hpp"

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

// Every sample screen on the attached screen, page-flipped on vsync, `seconds` each.
int showOnKms(const display::KmsConfig& config, const display::RendererOptions& options,
              double seconds) {
  auto kms = display::KmsBackend::create(config);
  if (!kms) {
    std::fprintf(stderr, "tandem screens: %s\n", kms.error().message.c_str());
    return kExitFailure;
  }
  display::KmsBackend& b = **kms;
  auto renderer = display::Renderer::create(b.size(), options);
  if (!renderer) {
    std::fprintf(stderr, "tandem screens: %s\n", renderer.error().message.c_str());
    return kExitFailure;
  }
  std::printf("showing on %s\n", b.describe().c_str());
  for (const auto& [name, screen] : display::sampleScreens()) {
    std::printf("%s\n", name.c_str());
    std::fflush(stdout);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      // The last frame's flip: wait for its event on the DRM descriptor (as the frame loop does
      // with its sensors beside it), at most a refresh at a time.
      if (b.presentPending()) {
        pollfd p{b.completionFd(), POLLIN, 0};
        if (poll(&p, 1, 50) > 0) {
          if (auto done = b.onCompletionReady(); !done) {
            std::fprintf(stderr, "tandem screens: %s\n", done.error().message.c_str());
            return kExitFailure;
          }
        }
        continue;
      }
      auto ok = b.beginFrame();
      if (ok) {
        (*renderer)->render(screen, b.size());
        ok = b.present();
      }
      if (!ok) {
        std::fprintf(stderr, "tandem screens: %s\n", ok.error().message.c_str());
        return kExitFailure;
      }
    }
  }
  const display::KmsCounters c = b.counters();
  std::printf(
      "%llu flips, %llu modesets, %llu unplugs, %llu frames dropped while unplugged, "
      "%llu flip timeouts (%llu completed late)\n",
      static_cast<unsigned long long>(c.flips), static_cast<unsigned long long>(c.modesets),
      static_cast<unsigned long long>(c.unplugs),
      static_cast<unsigned long long>(c.droppedWhileUnplugged),
      static_cast<unsigned long long>(c.flipTimeouts),
      static_cast<unsigned long long>(c.lateFlipEvents));
  return kExitOk;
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
    return showOnKms(config, options, *each);
  }

  std::error_code ec;
  std::filesystem::create_directories(*out, ec);
  if (ec) {
    std::fprintf(stderr, "tandem screens: cannot create %s: %s\n", out->c_str(),
                 ec.message().c_str());
    return kExitFailure;
  }
  auto backend = display::OffscreenBackend::create(*size);
  if (!backend) {
    std::fprintf(stderr, "tandem screens: %s\n", backend.error().message.c_str());
    return kExitFailure;
  }
  auto renderer = display::Renderer::create(*size, options);
  if (!renderer) {
    std::fprintf(stderr, "tandem screens: %s\n", renderer.error().message.c_str());
    return kExitFailure;
  }
  display::OffscreenBackend& b = **backend;
  display::Renderer& r = **renderer;

  const auto write = [&](const std::string& name, const display::Screen& screen) -> bool {
    if (auto ok = b.beginFrame(); !ok) {
      std::fprintf(stderr, "tandem screens: %s\n", ok.error().message.c_str());
      return false;
    }
    r.render(screen, *size);
    if (auto ok = b.present(); !ok) {
      std::fprintf(stderr, "tandem screens: %s: %s\n", name.c_str(), ok.error().message.c_str());
      return false;
    }
    const std::string path = (std::filesystem::path(*out) / (name + ".png")).string();
    if (auto ok = b.writePng(path); !ok) {
      std::fprintf(stderr, "tandem screens: %s\n", ok.error().message.c_str());
      return false;
    }
    std::printf("%s\n", path.c_str());
    return true;
  };

  for (const auto& [name, screen] : display::sampleScreens()) {
    if (!write(name, screen)) return kExitFailure;
  }
  // The session again in the other expert style and the other palette.
  const display::SessionScreen session = display::sampleSession();
  r.setExpertStyle(options.expertStyle == display::ExpertStyle::Ghost
                       ? display::ExpertStyle::Beside
                       : display::ExpertStyle::Ghost);
  if (!write(
          "06-session-" +
              std::string(options.expertStyle == display::ExpertStyle::Ghost ? "beside" : "ghost"),
          session)) {
    return kExitFailure;
  }
  r.setExpertStyle(options.expertStyle);
  r.setPalette(options.palette == Palette::ColourBlindSafe ? Palette::BlueToRed
                                                           : Palette::ColourBlindSafe);
  if (!write(std::string("06-session-") +
                 (options.palette == Palette::ColourBlindSafe ? "default-palette" : "colour-blind"),
             session)) {
    return kExitFailure;
  }
  std::fprintf(stderr, "tandem screens: %s, %s, %zu KiB of GPU memory\n", b.platform().c_str(),
               b.glRenderer().c_str(), r.gpuBytes() / 1024);
  return kExitOk;
}

}  // namespace tandem::cli
