// The configuration file (SPEC §10): defaults, every section read, and garbage refused with
// errors that name the file, line and key.

#include <gtest/gtest.h>

#include "config/config.hpp"

namespace tandem::config {
namespace {

std::string errors(std::string_view toml) {
  auto c = parseConfig(toml, "box.toml");
  return c ? std::string("(accepted)") : c.error().message;
}

TEST(Config, AnEmptyFileIsTheKiosk) {
  auto c = parseConfig("", "box.toml");
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->sensors.size(), 2u);
  EXPECT_EQ(c->sensors[0].kind, SensorKind::Kinect);
  EXPECT_EQ(c->screen.kind, ScreenKind::Kms);
  EXPECT_TRUE(c->inputs.gpio.enabled);
  EXPECT_EQ(c->inputs.gpio.startLine, 17);
  EXPECT_EQ(c->inputs.gpio.calibrateLine, -1);
  EXPECT_EQ(c->paths.stateDir, "/var/lib/tandem");
  EXPECT_EQ(c->paths.routinesDir, "/usr/share/tandem/routines");
  EXPECT_EQ(c->realtime.schedFifoPriority, 0);
  EXPECT_TRUE(c->grading.feedback);
}

TEST(Config, ReadsEverySection) {
  auto c = parseConfig(R"(
[[sensors]]
kind = "virtual"
placement = "front"
[[sensors]]
kind = "replay"
path = "/media/rec/left"
[[sensors]]
kind = "kinect"
serial = "A00366A08819045A"

[screen]
kind = "offscreen"
width = 1280
height = 720
out_dir = "/tmp/frames"
every_nth = 10

[inputs]
stdin = true
[inputs.gpio]
chip = "gpiochip2"
start = 5
calibrate = 6
next = 13
active_low = false
debounce_ms = 20
long_press_ms = 2000
[inputs.evdev]
device = "/dev/input/event3"
start_key = "KEY_SPACE"
calibrate_key = 46
next_key = "KEY_RIGHT"

[grading]
window = 90
palette = "colour-blind"
feedback = false

[realtime]
sched_fifo_priority = 50
mlockall = true

[import]
trusted_keys = ["/etc/tandem/keys/a.pub", "/etc/tandem/keys/b.pub"]

[paths]
state_dir = "/data/tandem"
routines_dir = "/opt/routines"
)",
                       "box.toml");
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->sensors.size(), 3u);
  EXPECT_EQ(c->sensors[0].placement, "front");
  EXPECT_EQ(c->sensors[1].path, "/media/rec/left");
  EXPECT_EQ(c->sensors[2].serial, "A00366A08819045A");
  EXPECT_EQ(c->screen.kind, ScreenKind::Offscreen);
  EXPECT_EQ(c->screen.width, 1280);
  EXPECT_EQ(c->screen.outDir, "/tmp/frames");
  EXPECT_EQ(c->screen.everyNth, 10);
  EXPECT_TRUE(c->inputs.stdinKeys);
  EXPECT_EQ(c->inputs.gpio.chip, "gpiochip2");
  EXPECT_EQ(c->inputs.gpio.nextLine, 13);
  EXPECT_FALSE(c->inputs.gpio.activeLow);
  EXPECT_EQ(c->inputs.gpio.longPressMs, 2000);
  EXPECT_EQ(c->inputs.evdev.startKey, 57);
  EXPECT_EQ(c->inputs.evdev.nextKey, 106);
  EXPECT_EQ(c->grading.window, 90u);
  EXPECT_EQ(c->grading.palette, Palette::ColourBlindSafe);
  EXPECT_FALSE(c->grading.feedback);
  EXPECT_EQ(c->realtime.schedFifoPriority, 50);
  EXPECT_TRUE(c->realtime.mlockall);
  ASSERT_EQ(c->import.trustedKeys.size(), 2u);
  EXPECT_EQ(c->paths.stateDir, "/data/tandem");
}

TEST(Config, GarbageGetsEveryErrorWithLineAndKey) {
  const std::string e = errors(R"([screen]
kind = "hdmi"
widht = 100
[[sensors]]
kind = "kinnect"
[inputs.gpio]
start = "seventeen"
debounce_ms = 9000
[realtime]
sched_fifo_priority = 120
[paths]
state_dir = "relative/dir"
)");
  EXPECT_NE(e.find("box.toml:2: screen.kind: must be one of kms, offscreen, not \"hdmi\""),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("box.toml:3: screen.widht: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("box.toml:5: sensors[0].kind: must be one of kinect, virtual, replay, not "
                   "\"kinnect\""),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("box.toml:7: inputs.gpio.start: must be a whole number"), std::string::npos)
      << e;
  EXPECT_NE(e.find("box.toml:8: inputs.gpio.debounce_ms: must lie from 0 to 500, not 9000"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("box.toml:10: realtime.sched_fifo_priority: must lie from 0 to 99, not 120"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("box.toml:12: paths.state_dir: must be an absolute path, not \"relative/dir\""),
            std::string::npos)
      << e;
}

TEST(Config, TomlSyntaxErrorsNameTheLine) {
  const std::string e = errors("[screen]\nkind = \"kms\"\nwidth = = 3\n");
  EXPECT_TRUE(e.starts_with("box.toml:3: ")) << e;
}

TEST(Config, RefusesInconsistentValues) {
  EXPECT_NE(errors("[[sensors]]\nkind = \"replay\"\n")
                .find("sensors[0].path: a replay sensor "
                      "needs the absolute path"),
            std::string::npos);
  EXPECT_NE(errors("[[sensors]]\nkind = \"virtual\"\nplacement = \"ceiling\"\n")
                .find("box.toml:3: sensors[0].placement: unknown placement \"ceiling\""),
            std::string::npos);
  EXPECT_NE(errors("[[sensors]]\nkind = \"kinect\"\npath = \"/x\"\n")
                .find("box.toml:3: sensors[0].path: is not used by a sensor of kind kinect"),
            std::string::npos);
  EXPECT_NE(errors("[inputs.gpio]\nstart = 5\nnext = 5\n")
                .find("box.toml:3: inputs.gpio.next: line 5 is already the start button"),
            std::string::npos);
  EXPECT_NE(errors("[inputs.evdev]\nstart_key = \"KEY_BANANA\"\n")
                .find("box.toml:2: inputs.evdev.start_key: unknown key name \"KEY_BANANA\""),
            std::string::npos);
  EXPECT_NE(errors("[screen]\nwidth = 640\n").find("width and height go together"),
            std::string::npos);
  EXPECT_NE(errors("sensors = 3\n").find("box.toml:1: sensors: must be an array of tables"),
            std::string::npos);
  EXPECT_NE(errors("screen = 3\n").find("box.toml:1: screen: must be a table"), std::string::npos);
  EXPECT_NE(errors("[import]\ntrusted_keys = [\"key.pub\"]\n")
                .find("box.toml:2: import.trusted_keys[0]: must be the absolute path"),
            std::string::npos);
  EXPECT_NE(errors("[colour]\n").find("box.toml:1: colour: unknown key"), std::string::npos);
  EXPECT_NE(errors("[[sensors]]\nkind = \"kinect\"\nserial = \"A0 03\"\n")
                .find("box.toml:3: sensors[0].serial: must be the Kinect's serial"),
            std::string::npos);
}

TEST(Config, TheSessionViewIsThreeQuarterUnlessTheFrontIsAskedFor) {
  auto none = parseConfig("", "box.toml");
  ASSERT_TRUE(none) << none.error().message;
  EXPECT_EQ(none->screen.view, ScreenView::ThreeQuarter);
  auto front = parseConfig("[screen]\nview = \"front\"\n", "box.toml");
  ASSERT_TRUE(front) << front.error().message;
  EXPECT_EQ(front->screen.view, ScreenView::Front);
  EXPECT_NE(errors("[screen]\nview = \"side\"\n")
                .find("box.toml:2: screen.view: must be one of three-quarter, front, not \"side\""),
            std::string::npos)
      << errors("[screen]\nview = \"side\"\n");
}

TEST(Config, AMissingDefaultFileIsTheDefaultsAndANamedOneIsAnError) {
  EXPECT_TRUE(loadConfig("/nonexistent/tandem.toml", false));
  auto named = loadConfig("/nonexistent/tandem.toml", true);
  ASSERT_FALSE(named);
  EXPECT_NE(named.error().message.find("/nonexistent/tandem.toml"), std::string::npos);
}

}  // namespace
}  // namespace tandem::config
