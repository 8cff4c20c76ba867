// drm1-cli's command line: commands, common options anywhere, each command's checks.
#include <gtest/gtest.h>

#include "client_cli/cli.hpp"
#include "client_cli/errors.hpp"

using namespace drm1::client;

namespace {

Invocation parse(std::vector<std::string> args) { return parse_command_line(args); }

}  // namespace

TEST(CliArgs, DefaultsToTheShellOnLoopback7777) {
  const Invocation inv = parse({});
  EXPECT_EQ(inv.command, "shell");
  EXPECT_EQ(inv.client.host, "127.0.0.1");
  EXPECT_EQ(inv.client.port, 7777);
  EXPECT_EQ(inv.client.name, "drm1-cli");
  EXPECT_FALSE(inv.client.observer);
  EXPECT_EQ(inv.client.timeout, std::chrono::milliseconds(10000));
}

TEST(CliArgs, CommonOptionsBeforeAndAfterTheCommand) {
  const Invocation a = parse({"--host", "10.0.0.2", "--port", "7800", "--name", "ann", "key", "cargo_lander1", "q",
                              "--shift", "--observer", "--mission", "m2"});
  EXPECT_EQ(a.command, "key");
  EXPECT_EQ(a.client.host, "10.0.0.2");
  EXPECT_EQ(a.client.port, 7800);
  EXPECT_EQ(a.client.name, "ann");
  EXPECT_EQ(a.client.mission, "m2");
  EXPECT_TRUE(a.client.observer);
  EXPECT_EQ(a.vessel, "cargo_lander1");
  EXPECT_EQ(a.key, "q");
  EXPECT_TRUE(a.shift);
  EXPECT_FALSE(a.ctrl);
  const Invocation b = parse({"key", "v", "-", "--ctrl"});
  EXPECT_EQ(b.key, "-");
  EXPECT_TRUE(b.ctrl);
  EXPECT_EQ(parse({"key", "v", "--", "-x"}).key, "-x");
}

TEST(CliArgs, PingHasAShorterTimeout) {
  EXPECT_EQ(parse({"ping"}).client.timeout, std::chrono::milliseconds(5000));
  EXPECT_EQ(parse({"ping", "--timeout", "0.5"}).client.timeout, std::chrono::milliseconds(500));
}

TEST(CliArgs, RecordRunRenderCapture) {
  const Invocation r = parse({"record", "--vessel", "v", "--rate", "5", "--out", "f.csv", "--duration", "30",
                              "--fields", "lat_deg,touchdown.miss_m"});
  EXPECT_EQ(r.vessel, "v");
  EXPECT_DOUBLE_EQ(r.rate_hz, 5);
  EXPECT_EQ(r.out, "f.csv");
  ASSERT_TRUE(r.duration_s);
  EXPECT_DOUBLE_EQ(*r.duration_s, 30);
  EXPECT_EQ(r.fields, (std::vector<std::string>{"lat_deg", "touchdown.miss_m"}));
  EXPECT_FALSE(parse({"record", "--vessel", "v", "--rate", "5", "--out", "f.csv"}).duration_s);

  const Invocation b = parse({"run", "bots/autoland.bot", "--var", "warp=1000", "--var", "lander=x", "--max-time", "90"});
  EXPECT_EQ(b.bot_file, "bots/autoland.bot");
  EXPECT_EQ(b.vars.at("warp"), "1000");
  EXPECT_EQ(b.vars.at("lander"), "x");
  EXPECT_DOUBLE_EQ(*b.max_time_s, 90);

  const Invocation p = parse({"render", "cargo_lander1", "--camera", "orbit", "--size", "320x200", "--hud", "-o", "a.png"});
  EXPECT_EQ(p.vessel, "cargo_lander1");
  EXPECT_EQ(p.camera, "orbit");
  EXPECT_EQ(p.width, 320);
  EXPECT_EQ(p.height, 200);
  EXPECT_TRUE(p.hud);
  EXPECT_EQ(p.out, "a.png");

  const Invocation c = parse({"capture", "v", "--every", "10", "--out", "frames"});
  EXPECT_DOUBLE_EQ(c.every_s, 10);
  EXPECT_EQ(c.out, "frames");
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_TRUE(c.camera.empty());
}

TEST(CliArgs, HelpAnywhere) {
  EXPECT_TRUE(parse({"--help"}).help);
  EXPECT_TRUE(parse({"help"}).help);
  EXPECT_TRUE(parse({"record", "-h"}).help);
  const std::string text = usage_text();
  for (const char* s : {"exit codes", "record", "capture", "render", "ping", "--token-file", "BOTS.md"})
    EXPECT_NE(text.find(s), std::string::npos) << s;
}

TEST(CliArgs, BadUsageIsRefusedWithAReason) {
  const std::vector<std::vector<std::string>> bad = {
      {"fly"},
      {"key", "v"},
      {"key", "v", "q", "extra"},
      {"key", "v", "q", "--bogus"},
      {"--port", "0", "ping"},
      {"--port", "70000", "ping"},
      {"--port", "x", "ping"},
      {"--name", "", "list"},
      {"hud"},
      {"record", "--vessel", "v", "--rate", "5"},
      {"record", "--vessel", "v", "--rate", "500", "--out", "f"},
      {"record", "--vessel", "v", "--out", "f", "--duration", "-1"},
      {"run"},
      {"run", "b.bot", "--var", "novalue"},
      {"render", "v"},
      {"render", "v", "-o", "a.png", "--camera", "sideways"},
      {"render", "v", "-o", "a.png", "--size", "640"},
      {"render", "v", "-o", "a.png", "--size", "4000x300"},
      {"capture", "v", "--out", "d"},
      {"capture", "v", "--every", "0", "--out", "d"},
      {"ping", "--shift"},
  };
  for (const auto& args : bad) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_THROW(parse(args), UsageError) << joined;
  }
}

TEST(CliArgs, SizeParsing) {
  EXPECT_EQ(parse_size("640x480"), std::make_pair(640, 480));
  EXPECT_EQ(parse_size("1920x1080"), std::make_pair(1920, 1080));
  EXPECT_EQ(parse_size("16x16"), std::make_pair(16, 16));
  for (const char* bad : {"640", "x480", "640x", "640x480x2", "640 x480", "15x480", "1921x1080", "-640x480"})
    EXPECT_THROW(parse_size(bad), UsageError) << bad;
}
