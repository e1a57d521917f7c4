#include "pushmog/sim/cell/world_frame_provider.hpp"

#include <stdexcept>
#include <utility>

namespace pushmog::sim::cell {

WorldFrameProvider::WorldFrameProvider(std::shared_ptr<PhysicsTable> table, RenderSettings settings)
    : table_(std::move(table)), settings_(std::move(settings)) {
  if (!table_) throw std::invalid_argument("WorldFrameProvider: no physics table");
  frame();
}

std::shared_ptr<const CameraFrame> WorldFrameProvider::frame() {
  std::lock_guard lock(mutex_);
  // Read before observing: a step in between leaves the frame newer than its count, which
  // only costs one more drawing.
  const std::uint64_t steps = table_->steps();
  if (drawn_ && steps == drawn_steps_) return drawn_;
  Rendering rendering = render_scene(table_->observe().scene, settings_);
  drawn_ = std::make_shared<const CameraFrame>(CameraFrame{std::move(rendering.colour), std::move(rendering.depth)});
  drawn_steps_ = steps;
  return drawn_;
}

}  // namespace pushmog::sim::cell
