// The server's door to the renderer: one render thread started on the first request, a bounded
// queue in front of it, and `render` requests answered with a PNG in base64 or `busy`.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <cstdint>

#include <nlohmann/json_fwd.hpp>

namespace drm1::render {
class RenderService;
struct RenderJob;
struct SceneSnapshot;
}

namespace drm1 {
class World;
}

namespace drm1::server {

class RenderGateway {
 public:
  explicit RenderGateway(std::size_t capacity = 4);
  ~RenderGateway();

  /// True when a request now would be refused (every slot taken). Any thread.
  bool full() const;
  /// On the tick thread: captures the world now and queues the picture. `reply` gets the `ok`
  /// (PNG in base64) or the `error`, on the render thread; `busy` at once when full.
  void request(const World& world, std::int64_t tick, const render::RenderJob& job, const std::string& hud_for,
               const nlohmann::json& id, std::function<void(nlohmann::json)> reply);

 private:
  render::RenderService& service();
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::unique_ptr<render::RenderService> service_;
  // The last capture, for the other requests of the same tick of the same world.
  std::shared_ptr<const render::SceneSnapshot> cached_;
  const World* cached_world_ = nullptr;
  std::int64_t cached_tick_ = -1;
  std::string cached_hud_for_;
};

}  // namespace drm1::server
