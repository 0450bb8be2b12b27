#include <array>

#include "cli/command.hpp"

namespace tandem::cli {

// One line per command; each lives in its own cmd_*.cpp.
int runScore(std::span<const std::string_view> args);
int runTrend(std::span<const std::string_view> args);
int runVersion(std::span<const std::string_view> args);
int runScreens(std::span<const std::string_view> args);
int runSensors(std::span<const std::string_view> args);
int runSimulate(std::span<const std::string_view> args);
int runDemo(std::span<const std::string_view> args);
int runKiosk(std::span<const std::string_view> args);
int runRoutines(std::span<const std::string_view> args);
int runConfig(std::span<const std::string_view> args);

std::span<const Command> commands() {
  static constexpr std::array kCommands = {
      Command{"score", "grade a skeleton recording against an expert's", runScore},
      Command{"trend", "Mann-Kendall trend of a series of session costs", runTrend},
      Command{"version", "print the firmware version", runVersion},
      Command{"screens", "render every kiosk screen with sample states to PNG", runScreens},
      Command{"sensors", "list and stream the Kinects [--stream S] [--save-depth F.png] [--json]",
              runSensors},
      Command{"simulate", "render the virtual Kinect (exercise, sensors) to files", runSimulate},
      Command{"demo", "the whole kiosk on two virtual Kinects, idle to result [--out DIR]", runDemo},
      Command{"kiosk", "the kiosk service: sensors, buttons, screen [--config FILE] [--state DIR]", runKiosk},
      Command{"routines", "list the routine library [--json]; make the shipped ones", runRoutines},
      Command{"config", "check a configuration file: config check FILE", runConfig},
  };
  return kCommands;
}

}  // namespace tandem::cli
