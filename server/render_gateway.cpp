// Render requests: the mission captures the scene on the tick thread (microseconds); this draws
// and encodes it on the render thread.
#include "server/render_gateway.hpp"

#include <nlohmann/json.hpp>

#include "protocol/base64.hpp"
#include "protocol/wire.hpp"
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

void RenderGateway::draw(std::shared_ptr<const render::SceneSnapshot> scene,
                         const render::RenderJob& job, const nlohmann::json& id,
                         std::function<void(nlohmann::json)> reply) {
  render::RenderService& svc = service();
  const bool queued = svc.submit(std::move(scene), job, [id, reply](render::RenderResult r) {
    if (!r.ok) {
      reply(
          protocol::error_reply(id, protocol::ErrorCode::BadValue, "cannot draw that: " + r.error));
      return;
    }
    nlohmann::json ok = protocol::ok_reply(id);
    ok["png_base64"] = protocol::base64_encode(r.png);
    ok["width"] = r.width;
    ok["height"] = r.height;
    ok["tick"] = r.tick;
    ok["t"] = r.t_s;
    ok["draw_ms"] = r.draw_ms;
    ok["draw_cpu_ms"] = r.draw_cpu_ms;
    reply(std::move(ok));
  });
  if (!queued)
    reply(protocol::error_reply(
        id, protocol::ErrorCode::Busy,
        "the renderer has " + std::to_string(capacity_) + " pictures to draw: ask again shortly"));
}

}  // namespace drm1::server
