// A Renderer on its own thread behind a bounded queue: the simulation submits and never waits.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/camera.hpp"
#include "render/scene_snapshot.hpp"

namespace drm1::render {

struct RenderJob {
  CameraRequest camera;
  int width = 640;
  int height = 480;
  bool hud = false;
};

struct RenderResult {
  bool ok = false;
  std::vector<std::uint8_t> png;  // when ok
  std::string error;              // when not: what was wrong (RenderError's message)
  double t_s = 0.0;               // mission time and tick of the snapshot drawn
  std::int64_t tick = 0;
  int width = 0;
  int height = 0;
  double draw_ms = 0.0;      // the render thread's wall time to draw and encode this picture
  double draw_cpu_ms = 0.0;  // and its own CPU time for it (llvmpipe's helper threads apart)
};

struct RenderServiceOptions {
  std::size_t capacity = 4;  // jobs waiting or being drawn; submit refuses beyond this
};

class RenderService {
 public:
  /// Starts the render thread, which creates its Renderer (OSMesa context) itself.
  explicit RenderService(RenderServiceOptions options = {});
  /// Stops taking jobs, lets the one being drawn finish (its callback runs on the render
  /// thread), joins the thread, then answers the jobs still waiting with an error ("render
  /// service stopped") on the destroying thread.
  ~RenderService();
  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

  /// Queues a job; false at once, queueing nothing, when `capacity` jobs are already waiting or
  /// being drawn (the caller answers "busy"). `done` runs on the render thread.
  bool submit(std::shared_ptr<const SceneSnapshot> scene, RenderJob job,
              std::function<void(RenderResult)> done);

  /// Jobs waiting or being drawn now.
  std::size_t pending() const;
  std::size_t capacity() const { return options_.capacity; }
  /// The renderer's context profile ("core" or "compatibility"), once the thread has made it
  /// (waits for that); empty when the context could not be created (every job then fails).
  std::string profile() const;

 private:
  struct Item {
    std::shared_ptr<const SceneSnapshot> scene;
    RenderJob job;
    std::function<void(RenderResult)> done;
  };
  void run();

  RenderServiceOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  mutable std::condition_variable ready_cv_;
  std::deque<Item> queue_;
  std::size_t in_flight_ = 0;
  bool stopping_ = false;
  bool ready_ = false;
  std::string profile_;
  std::string start_error_;
  std::thread thread_;
};

}  // namespace drm1::render
