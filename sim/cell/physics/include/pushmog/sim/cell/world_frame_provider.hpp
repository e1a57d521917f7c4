// The simulated cell's camera over the physics world: each frame is the simulated camera's
// rendering (sim::render_scene) of the table as it is now, i.e. PhysicsTable::observe(): the
// objects on the table, none in the hand or taken away, in the original workspace so that the
// ArUco markers stay where the controller's calibration found them.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>

#include "pushmog/sim/cell/frame_provider.hpp"
#include "pushmog/sim/cell/physics_table.hpp"
#include "pushmog/sim/scene_renderer.hpp"

namespace pushmog::sim::cell {

class WorldFrameProvider final : public FrameProvider {
 public:
  // Draws the table at once, so that bad settings throw here (std::invalid_argument, as
  // render_scene does) rather than at the first request; also for a null table.
  explicit WorldFrameProvider(std::shared_ptr<PhysicsTable> table, RenderSettings settings = {});
  // The frame is drawn again only once the world has stepped since the last one: snapshots of
  // a still table cost nothing and are identical. Throws ObservationError.
  std::shared_ptr<const CameraFrame> frame() override;

 private:
  std::shared_ptr<PhysicsTable> table_;
  RenderSettings settings_;
  std::mutex mutex_;
  std::shared_ptr<const CameraFrame> drawn_;
  std::uint64_t drawn_steps_ = 0;  // the world's steps when drawn_ was observed
};

}  // namespace pushmog::sim::cell
