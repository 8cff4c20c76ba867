// The server's door to the renderer: one render thread started on the first request, a bounded
// queue in front of it, and `render` requests answered with a PNG in base64 or `busy`.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>

#include <nlohmann/json_fwd.hpp>

namespace drm1::render {
class RenderService;
struct RenderJob;
struct SceneSnapshot;
}

namespace drm1::server {

class RenderGateway {
 public:
  explicit RenderGateway(std::size_t capacity = 4);
  ~RenderGateway();

  /// True when a request now would be refused (every slot taken). Any thread.
  bool full() const;
  /// Queues a picture of a scene the mission captured (any thread; the tick thread's reply sink
  /// calls it). `reply` gets the `ok` (PNG in base64) or the `error`, on the render thread;
  /// `busy` at once when full.
  void draw(std::shared_ptr<const render::SceneSnapshot> scene, const render::RenderJob& job,
            const nlohmann::json& id, std::function<void(nlohmann::json)> reply);

 private:
  render::RenderService& service();
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::unique_ptr<render::RenderService> service_;
};

}  // namespace drm1::server
