// The OSMesa renderer: one software GL context that draws scene snapshots into images.
#pragma once

#include <memory>
#include <string>

#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/scene_snapshot.hpp"

namespace drm1::render {

class Renderer {
 public:
  /// Creates the OSMesa context: a core profile (3.3 or later) where Mesa offers one, else a
  /// compatibility context. Throws RenderError when neither can be made.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws the scene as `camera` sees it. `width` x `height` must be within 1..1920 x 1..1080.
  /// `draw_hud` overlays the camera vessel's HUD text (captured with CaptureOptions::hud_for)
  /// or, without one, a status line. Throws RenderError for a bad size, an unknown vessel or
  /// base, or a camera that cannot be placed. Call from one thread only (the context's).
  Image render(const SceneSnapshot& scene, const CameraRequest& camera, int width, int height,
               bool draw_hud);

  /// "core" or "compatibility": which context Mesa gave.
  const std::string& profile() const;
  /// GL_VERSION and GL_RENDERER of the context, e.g. "4.5 (Core Profile) Mesa 22.3.6, llvmpipe".
  const std::string& gl_description() const;
  /// Drops cached terrain (for benchmarks of a cold frame); pictures do not depend on it.
  void clear_caches();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace drm1::render
