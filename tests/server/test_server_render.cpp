// Pictures over the protocol: a PNG of the vessel in base64, errors for what cannot be drawn,
// `busy` beyond the renderer's queue, and a burst that leaves the tick alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "protocol/base64.hpp"
#include "render/png.hpp"
#include "server_fixture.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;

TEST(ServerRender, AVesselPictureComesBackAsAPng) {
  TestServer server(test_options());
  LineClient c(server.port());
  c.hello("painter", {{"role", "observer"}});
  const json r = c.request({{"type", "render"},
                            {"vessel", "cargo_lander1"},
                            {"width", 320},
                            {"height", 240},
                            {"hud", true}},
                           60s);
  ASSERT_EQ(r["type"], "ok") << r.dump().substr(0, 300);
  EXPECT_EQ(r["width"], 320);
  EXPECT_EQ(r["height"], 240);
  EXPECT_GT(r["tick"].get<std::int64_t>(), 0);
  const auto text = protocol::base64_decode(r["png_base64"].get<std::string>());
  ASSERT_TRUE(text);
  const std::vector<std::uint8_t> png(text->begin(), text->end());
  const render::Image img = render::decode_png(png);
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 240);
  // Not a blank frame: the centre (the lander) differs from the corner (space).
  auto px = [&](int x, int y) { return &img.rgba[(static_cast<std::size_t>(y) * 320 + x) * 4]; };
  int differing = 0;
  for (int y = 100; y < 140; ++y)
    for (int x = 140; x < 180; ++x) differing += std::abs(px(x, y)[0] - px(2, 2)[0]) > 20 ? 1 : 0;
  EXPECT_GT(differing, 50);
}

TEST(ServerRender, WhatCannotBeDrawnIsRefused) {
  TestServer server(test_options());
  LineClient c(server.port());
  c.hello("painter");
  EXPECT_EQ(c.request({{"type", "render"}, {"vessel", "ghost"}})["code"], "unknown_vessel");
  EXPECT_EQ(c.request({{"type", "render"}, {"vessel", "cargo_lander1"}, {"width", 4000}})["code"],
            "bad_value");
  EXPECT_EQ(
      c.request({{"type", "render"}, {"vessel", "cargo_lander1"}, {"height", "tall"}})["code"],
      "bad_type");
  EXPECT_EQ(c.request({{"type", "render"},
                       {"camera", {{"mode", "sideways"}}},
                       {"vessel", "cargo_lander1"}})["code"],
            "bad_value");
  EXPECT_EQ(c.request({{"type", "render"}, {"camera", {{"mode", "free"}}}})["code"],
            "missing_field");
  EXPECT_EQ(c.request({{"type", "render"}})["code"], "missing_field");
}

TEST(ServerRender, ABurstIsRefusedBeyondTheQueueAndLeavesTheTickAlone) {
  TestServer server(test_options());
  LineClient c(server.port());
  c.hello("painter");
  // The mission's clock, on a connection of its own: the painter's carries only pictures.
  LineClient clock(server.port());
  clock.hello("clock", {{"role", "observer"}});
  subscribe_to_ticks(clock);
  // Warm the renderer (its context and terrain) so the burst measures steady work.
  ASSERT_EQ(
      c.request({{"type", "render"}, {"vessel", "cargo_lander1"}, {"width", 64}, {"height", 48}},
                60s)["type"],
      "ok");
  // The ticks so far (up to 150), for the message below: what a tick cost before the burst.
  const json before = c.request({{"type", "stats"}, {"window", 150}});
  // 150 ticks (three seconds at 50 Hz) of bursts: ten requests at once every 15 ticks, far more
  // than the queue holds.
  int ok = 0, busy = 0, sent = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t first_tick = clock.request({{"type", "stats"}})["tick"];
  for (std::int64_t tick = first_tick; tick < first_tick + 150;) {
    std::string burst;
    for (int i = 0; i < 10; ++i, ++sent)
      burst += json({{"type", "render"},
                     {"id", sent},
                     {"vessel", "cargo_lander1"},
                     {"width", 640},
                     {"height", 480}})
                   .dump() +
               "\n";
    c.send_raw(burst);
    tick = wait_for_tick(clock, tick + 15)["tick"];
  }
  const double burst_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const json during = c.request({{"type", "stats"}, {"window", static_cast<int>(burst_s * 50)}});
  std::vector<double> draw_cpu_ms;
  std::int64_t drawn_first_tick = INT64_MAX, drawn_last_tick = 0;
  while (ok + busy < sent) {
    auto m = c.wait_for(
        [](const json& j) {
          return j.contains("id") && j["id"].is_number_integer() && j["id"] < 1000;
        },
        60s);
    ASSERT_TRUE(m) << ok << " ok, " << busy << " busy of " << sent;
    if ((*m)["type"] == "ok") {
      ++ok;
      EXPECT_GE((*m)["draw_ms"].get<double>(), (*m)["draw_cpu_ms"].get<double>() * 0.5);
      draw_cpu_ms.push_back((*m)["draw_cpu_ms"].get<double>());
      drawn_first_tick = std::min(drawn_first_tick, (*m)["tick"].get<std::int64_t>());
      drawn_last_tick = std::max(drawn_last_tick, (*m)["tick"].get<std::int64_t>());
    } else if ((*m)["code"] == "busy") {
      ++busy;
    } else {
      FAIL() << *m;
    }
  }
  EXPECT_GE(ok, 4);
  EXPECT_GE(busy, 10) << "bursts of ten must overflow a queue of four";
  // The tick only captures a snapshot (microseconds); the drawing and encoding (tens of ms a
  // frame) is on the render thread. Were a frame drawn on the tick thread, the tick's CPU time
  // would carry it at least once in every frame drawn: 4 and more frames in 150 ticks, so
  // its p99. The wall time of a tick is not asserted: on two cores the render threads and
  // other processes take the CPU from it, which says nothing about whose work the tick did.
  std::sort(draw_cpu_ms.begin(), draw_cpu_ms.end());
  const double frame_cpu_ms = draw_cpu_ms[draw_cpu_ms.size() / 2];
  EXPECT_LT(during["tick_cpu_ms"]["p99"].get<double>(), 0.5 * frame_cpu_ms)
      << "before " << before["tick_cpu_ms"] << " during " << during["tick_cpu_ms"] << ", a frame "
      << frame_cpu_ms << " ms of CPU";
  // And the world went on while the pictures were drawn: the frames show ticks spread over
  // the burst, not one snapshot the tick loop stopped at.
  EXPECT_GT(drawn_last_tick - drawn_first_tick, static_cast<std::int64_t>(burst_s * 50 * 0.5))
      << "frames drew ticks " << drawn_first_tick << " to " << drawn_last_tick;
}

}  // namespace
}  // namespace drm1::test
