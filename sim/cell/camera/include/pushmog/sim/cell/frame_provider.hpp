// What the simulated cell's camera sees: an abstract source of frames, and the default one,
// a scene drawn by the simulated camera (sim::render_scene). The physics world will put its
// table behind it through set_scene().
#pragma once

#include <memory>
#include <mutex>
#include <optional>

#include "pushmog/planner/perception.hpp"
#include "pushmog/planner/scene.hpp"
#include "pushmog/sim/scene_renderer.hpp"

namespace pushmog::sim::cell {

struct CameraFrame {
  perception::ColourImage colour;
  std::optional<perception::DepthImage> depth;
};

// Called from the snapshot endpoint's request threads, concurrently: implementations must be
// thread-safe. Exceptions it throws reach the client as HTTP 500 with their message.
class FrameProvider {
 public:
  virtual ~FrameProvider() = default;
  virtual std::shared_ptr<const CameraFrame> frame() = 0;
};

// Draws the scene once per set_scene(), so that snapshots of a table that has not changed cost
// nothing and are identical (a still table through a real camera differs only by noise).
class SceneFrameProvider final : public FrameProvider {
 public:
  // Draws the scene at once, so that bad settings throw here (std::invalid_argument, as
  // render_scene does) rather than at the first request.
  explicit SceneFrameProvider(planner::Scene scene, RenderSettings settings = {});
  // Later frames show `scene`; it is drawn at the first of them.
  void set_scene(planner::Scene scene);
  std::shared_ptr<const CameraFrame> frame() override;

 private:
  std::mutex mutex_;
  planner::Scene scene_;
  RenderSettings settings_;
  std::shared_ptr<const CameraFrame> drawn_;  // null when scene_ has not been drawn yet
};

}  // namespace pushmog::sim::cell
