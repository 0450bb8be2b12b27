#pragma once
// Every kiosk screen with sample states (display/samples.hpp, SPEC §10), drawn by the kiosk's
// display: to PNG files off-screen (the session screen also in the other expert style and the
// other palette), or on the attached screen, page-flipped on vsync, some seconds each.
// \context the calling thread (it holds the GL context); progress goes to stdout, errors are
// returned.

#include <string>

#include "display/kms_backend.hpp"
#include "display/renderer.hpp"

namespace tandem::app {

// Writes DIR/<name>.png for each sample screen, printing each path.
Result<void> writeSampleScreens(const std::string& dir, display::Size size,
                                const display::RendererOptions& options);
// Shows each sample screen for `seconds`, then prints KMS's counters.
Result<void> showSampleScreens(const display::KmsConfig& kms,
                               const display::RendererOptions& options, double seconds);

}  // namespace tandem::app
