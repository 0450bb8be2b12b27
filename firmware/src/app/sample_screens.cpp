#include "app/sample_screens.hpp"

#include <poll.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/kiosk_display.hpp"
#include "core/base/clock.hpp"
#include "display/samples.hpp"

namespace tandem::app {

Result<void> writeSampleScreens(const std::string& dir, display::Size size,
                                const display::RendererOptions& options) {
  DisplayPlan plan;
  plan.where = DisplayPlan::Where::Offscreen;
  plan.offscreenSize = size;
  plan.renderer = options;
  auto opened = KioskDisplay::open(plan);
  if (!opened) return std::unexpected(opened.error());
  display::OffscreenBackend& b = *(*opened)->offscreen();
  display::Renderer& r = (*opened)->renderer();

  const auto write = [&](const std::string& name, const display::Screen& screen) -> Result<void> {
    if (auto ok = b.beginFrame(); !ok) return ok;
    r.render(screen, size);
    if (auto ok = b.present(); !ok) return fail(ok.error().code, name + ": " + ok.error().message);
    const std::string path = (std::filesystem::path(dir) / (name + ".png")).string();
    if (auto ok = b.writePng(path); !ok) return ok;
    std::printf("%s\n", path.c_str());
    return {};
  };
  for (const auto& [name, screen] : display::sampleScreens()) {
    if (auto ok = write(name, screen); !ok) return ok;
  }
  // The session again in the other expert style and the other palette.
  const display::SessionScreen session = display::sampleSession();
  const bool ghost = options.expertStyle == display::ExpertStyle::Ghost;
  r.setExpertStyle(ghost ? display::ExpertStyle::Beside : display::ExpertStyle::Ghost);
  if (auto ok = write("06-session-" + std::string(ghost ? "beside" : "ghost"), session); !ok)
    return ok;
  r.setExpertStyle(options.expertStyle);
  const bool colourBlind = options.palette == Palette::ColourBlindSafe;
  r.setPalette(colourBlind ? Palette::BlueToRed : Palette::ColourBlindSafe);
  if (auto ok = write(
          std::string("06-session-") + (colourBlind ? "default-palette" : "colour-blind"), session);
      !ok)
    return ok;
  std::fprintf(stderr, "tandem screens: %s, %s, %zu KiB of GPU memory\n", b.platform().c_str(),
               b.glRenderer().c_str(), r.gpuBytes() / 1024);
  return {};
}

Result<void> showSampleScreens(const display::KmsConfig& kms,
                               const display::RendererOptions& options, double seconds) {
  DisplayPlan plan;
  plan.where = DisplayPlan::Where::Attached;
  plan.kms = kms;
  plan.renderer = options;
  auto opened = KioskDisplay::open(plan);
  if (!opened) return std::unexpected(opened.error());
  display::KmsBackend& b = *(*opened)->attached();
  display::Renderer& r = (*opened)->renderer();
  std::printf("showing on %s\n", b.describe().c_str());
  for (const auto& [name, screen] : display::sampleScreens()) {
    std::printf("%s\n", name.c_str());
    std::fflush(stdout);
    const auto until = monotonicNow() + std::chrono::duration<double>(seconds);
    while (monotonicNow() < until) {
      // The last frame's flip: wait for its event on the DRM descriptor (as the frame loop does
      // with its sensors beside it), at most a refresh at a time.
      if (b.presentPending()) {
        pollfd p{b.completionFd(), POLLIN, 0};
        if (poll(&p, 1, 50) > 0) {
          if (auto done = b.onCompletionReady(); !done) return done;
        }
        continue;
      }
      auto ok = b.beginFrame();
      if (ok) {
        r.render(screen, b.size());
        ok = b.present();
      }
      if (!ok) return ok;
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
  return {};
}

}  // namespace tandem::app
