// Render requests: capture on the tick thread (microseconds), draw and encode on the render thread.
#include "server/render_gateway.hpp"

#include <nlohmann/json.hpp>

#include "protocol/base64.hpp"
#include "protocol/wire.hpp"
#include "render/capture_scene.hpp"
#include "render/render_service.hpp"

namespace drm1::server {

RenderGateway::RenderGateway(std::size_t capacity) : capacity_(capacity) {}
RenderGateway::~RenderGateway() = default;

render::RenderService& RenderGateway::service() {
  std::lock_guard lock(mutex_);
  // The OSMesa context is made on first use: a server nobody asks for pictures starts none.
  if (!service_)
    service_ = std::make_unique<render::RenderService>(render::RenderServiceOptions{capacity_});
  return *service_;
}

bool RenderGateway::full() const {
  std::lock_guard lock(mutex_);
  return service_ && service_->pending() >= service_->capacity();
}

void RenderGateway::request(const World& world, std::int64_t tick, const render::RenderJob& job,
                            const std::string& hud_for, const nlohmann::json& id,
                            std::function<void(nlohmann::json)> reply) {
  render::RenderService& svc = service();
  // Refuse before capturing: a burst costs the tick nothing for the requests that cannot run.
  bool queued = svc.pending() < svc.capacity();
  if (queued) {
    std::shared_ptr<const render::SceneSnapshot> scene;
    {
      // Requests of one tick share one capture (the HUD text, when asked, is per vessel).
      std::lock_guard lock(mutex_);
      if (cached_ && cached_world_ == &world && cached_tick_ == tick && cached_hud_for_ == hud_for)
        scene = cached_;
    }
    if (!scene) {
      auto fresh = std::make_shared<render::SceneSnapshot>(render::capture_scene(world, {hud_for}));
      fresh->tick = tick;
      scene = fresh;
      std::lock_guard lock(mutex_);
      cached_ = scene;
      cached_world_ = &world;
      cached_tick_ = tick;
      cached_hud_for_ = hud_for;
    }
    queued = svc.submit(scene, job, [id, reply](render::RenderResult r) {
      if (!r.ok) {
        reply(protocol::error_reply(id, protocol::ErrorCode::BadValue,
                                    "cannot draw that: " + r.error));
        return;
      }
      nlohmann::json ok = protocol::ok_reply(id);
      ok["png_base64"] = protocol::base64_encode(r.png);
      ok["width"] = r.width;
      ok["height"] = r.height;
      ok["tick"] = r.tick;
      ok["t"] = r.t_s;
      reply(std::move(ok));
    });
  }
  if (!queued)
    reply(protocol::error_reply(
        id, protocol::ErrorCode::Busy,
        "the renderer has " + std::to_string(capacity_) + " pictures to draw: ask again shortly"));
}

}  // namespace drm1::server
