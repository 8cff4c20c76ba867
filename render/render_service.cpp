// RenderService: one worker thread, a bounded deque, callbacks on the worker.
#include "render/render_service.hpp"

#include <malloc.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <exception>
#include <optional>

#include "render/png.hpp"
#include "render/renderer.hpp"
#include "world/thread_clock.hpp"

namespace drm1::render {

RenderService::RenderService(RenderServiceOptions options) : options_(options) {
  if (options_.capacity == 0) options_.capacity = 1;
  // Frames, PNGs and llvmpipe's tiles are megabytes: by default glibc maps and unmaps each one,
  // and every unmap takes the process's address-space lock that the simulation thread's page
  // faults wait on, behind a low-priority render thread (tick stalls of 2-8 ms, measured).
  // Keeping them in the heap lets the memory be reused instead.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  thread_ = std::thread([this] { run(); });
}

RenderService::~RenderService() {
  std::deque<Item> abandoned;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    abandoned.swap(queue_);
  }
  wake_.notify_all();
  thread_.join();
  for (Item& it : abandoned) {
    RenderResult r;
    r.error = "render service stopped";
    if (it.scene) {
      r.t_s = it.scene->t_s;
      r.tick = it.scene->tick;
    }
    if (it.done) it.done(std::move(r));
  }
}

bool RenderService::submit(std::shared_ptr<const SceneSnapshot> scene, RenderJob job,
                           std::function<void(RenderResult)> done) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || queue_.size() + in_flight_ >= options_.capacity) return false;
    queue_.push_back({std::move(scene), std::move(job), std::move(done)});
  }
  wake_.notify_one();
  return true;
}

std::size_t RenderService::pending() const {
  std::lock_guard lock(mutex_);
  return queue_.size() + in_flight_;
}

std::string RenderService::profile() const {
  std::unique_lock lock(mutex_);
  ready_cv_.wait(lock, [this] { return ready_; });
  return profile_;
}

void RenderService::run() {
  // Pictures yield the CPU to the simulation: on Linux a thread's nice value is its own and the
  // threads it starts inherit it, so llvmpipe's rasteriser threads (made with the context
  // below) run at this priority too. Failing to lower it only costs smoothness.
  setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), 10);
  std::optional<Renderer> renderer;
  std::string start_error;
  try {
    renderer.emplace();
  } catch (const std::exception& e) {
    start_error = e.what();
  }
  {
    std::lock_guard lock(mutex_);
    ready_ = true;
    profile_ = renderer ? renderer->profile() : std::string();
    start_error_ = start_error;
  }
  ready_cv_.notify_all();

  for (;;) {
    Item item;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      item = std::move(queue_.front());
      queue_.pop_front();
      ++in_flight_;
    }
    RenderResult r;
    r.width = item.job.width;
    r.height = item.job.height;
    if (item.scene) {
      r.t_s = item.scene->t_s;
      r.tick = item.scene->tick;
    }
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_ms();
    try {
      if (!renderer) throw RenderError("renderer unavailable: " + start_error);
      if (!item.scene) throw RenderError("no scene to draw");
      const Image img = renderer->render(*item.scene, item.job.camera, item.job.width,
                                         item.job.height, item.job.hud);
      r.png = encode_png(img);
      r.ok = true;
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    r.draw_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
    r.draw_cpu_ms = thread_cpu_ms() - cpu0;
    // The slot frees before the callback runs, so a callback may submit the next frame.
    {
      std::lock_guard lock(mutex_);
      --in_flight_;
    }
    if (item.done) {
      try {
        item.done(std::move(r));
      } catch (...) {
        // A failing callback must not take the render thread down with it.
      }
    }
  }
}

}  // namespace drm1::render
