// RenderService: bounded, never blocking the submitter, clean to destroy with work pending.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

#include "render/png.hpp"
#include "render/render_service.hpp"
#include "render_fixtures.hpp"

using namespace drm1;
using namespace drm1::render;
using namespace drm1::render::testing;

namespace {

std::shared_ptr<const SceneSnapshot> orbit_scene() {
  auto w = tutorial_until([](const World& world) { return world.mission_time_s() >= 5.0; });
  return std::make_shared<const SceneSnapshot>(capture_scene(*w));
}

RenderJob chase_job(int w = 160, int h = 120) {
  RenderJob job;
  job.camera.vessel = kLander;
  job.width = w;
  job.height = h;
  return job;
}

struct Results {
  std::mutex m;
  std::condition_variable cv;
  std::vector<RenderResult> got;
  void add(RenderResult r) {
    std::lock_guard lock(m);
    got.push_back(std::move(r));
    cv.notify_all();
  }
  bool wait_for(std::size_t n) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, std::chrono::seconds(60), [&] { return got.size() >= n; });
  }
};

}  // namespace

TEST(RenderService, BurstBeyondCapacityIsRefusedNotQueued) {
  const auto scene = orbit_scene();
  Results results;
  std::size_t accepted = 0, refused = 0;
  {
    RenderService service(RenderServiceOptions{.capacity = 3});
    for (int i = 0; i < 20; ++i) {
      if (service.submit(scene, chase_job(), [&](RenderResult r) { results.add(std::move(r)); }))
        ++accepted;
      else
        ++refused;
    }
    EXPECT_LE(service.pending(), 3u);
    EXPECT_GE(accepted, 3u);
    EXPECT_GE(refused, 10u);
    ASSERT_TRUE(results.wait_for(accepted));
    // Room again once the queue drained.
    EXPECT_TRUE(service.submit(scene, chase_job(), [&](RenderResult r) { results.add(std::move(r)); }));
    ASSERT_TRUE(results.wait_for(accepted + 1));
    EXPECT_EQ(service.profile(), "core");
  }
  for (const RenderResult& r : results.got) {
    EXPECT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.tick, scene->tick);
    const Image img = decode_png(r.png);
    EXPECT_EQ(img.width, 160);
    EXPECT_EQ(img.height, 120);
  }
}

TEST(RenderService, ErrorsComeBackAsResults) {
  const auto scene = orbit_scene();
  Results results;
  RenderService service;
  RenderJob bad = chase_job();
  bad.camera.vessel = "nobody";
  ASSERT_TRUE(service.submit(scene, bad, [&](RenderResult r) { results.add(std::move(r)); }));
  ASSERT_TRUE(service.submit(scene, chase_job(4000, 10), [&](RenderResult r) { results.add(std::move(r)); }));
  ASSERT_TRUE(results.wait_for(2));
  for (const RenderResult& r : results.got) {
    EXPECT_FALSE(r.ok);
    EXPECT_FALSE(r.error.empty());
  }
}

TEST(RenderService, DestructionWithPendingJobsIsClean) {
  const auto scene = orbit_scene();
  std::atomic<int> called{0}, ok{0};
  {
    RenderService service(RenderServiceOptions{.capacity = 4});
    for (int i = 0; i < 4; ++i)
      EXPECT_TRUE(service.submit(scene, chase_job(640, 480), [&](RenderResult r) {
        ++called;
        if (r.ok) ++ok;
      }));
  }
  // Every job was answered: drawn, or told the service stopped.
  EXPECT_EQ(called.load(), 4);
  EXPECT_LE(ok.load(), 4);
}
