#include "pushmog/sim/cell/frame_provider.hpp"

#include <utility>

namespace pushmog::sim::cell {

namespace {

std::shared_ptr<const CameraFrame> draw(const planner::Scene& scene, const RenderSettings& settings) {
  Rendering rendering = render_scene(scene, settings);
  return std::make_shared<const CameraFrame>(CameraFrame{std::move(rendering.colour), std::move(rendering.depth)});
}

}  // namespace

SceneFrameProvider::SceneFrameProvider(planner::Scene scene, RenderSettings settings)
    : scene_(std::move(scene)), settings_(std::move(settings)), drawn_(draw(scene_, settings_)) {}

void SceneFrameProvider::set_scene(planner::Scene scene) {
  std::lock_guard lock(mutex_);
  scene_ = std::move(scene);
  drawn_.reset();
}

std::shared_ptr<const CameraFrame> SceneFrameProvider::frame() {
  std::lock_guard lock(mutex_);
  if (!drawn_) drawn_ = draw(scene_, settings_);
  return drawn_;
}

}  // namespace pushmog::sim::cell
