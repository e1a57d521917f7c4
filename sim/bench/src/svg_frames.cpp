#include "pushmog/bench/svg_frames.hpp"

#include <cstdio>
#include <fstream>
#include <variant>

#include "pushmog/bench/disagreement.hpp"
#include "pushmog/drawing/figure_writers.hpp"
#include "pushmog/drawing/plan_drawing.hpp"

namespace pushmog::bench {

namespace {

using planner::Vec2;

// None of the plan drawing's colours: these outlines are physics, not the plan.
constexpr drawing::Colour kWorld{200, 0, 160};
constexpr double kWorldStroke = 1.2;  // px
constexpr double kWorldLabelSize = 8.0;  // px
constexpr const char* kWorldKey = "Magenta outlines: where physics left the objects after the step.";

// The true footprint: the prism's corners projected on the table, as the Observer sees it before its
// noise and separation.
std::vector<Vec2> footprint(const sim::SimWorld& world, std::size_t i) {
  std::vector<Vec2> projected;
  for (const sim::Vec3& v : world.object_vertices(i)) projected.push_back({v.x, v.y});
  return planner::convex_hull(projected).vertices();
}

// The observation with the trip's earlier pushes applied as the plan predicted them.
planner::Scene planned_against(const StepView& view) {
  planner::Scene scene = view.observation.scene;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) scene.objects[k].polygon = view.predicted.at(k);
  return scene;
}

// The executed step alone, with its cluster: the frame shows one step, drawn as /v1/render draws it.
planner::Plan executed_step(const StepView& view) {
  planner::Plan plan;
  plan.policy = view.plan.policy;
  const int cluster = std::visit([](const auto& step) { return step.cluster; }, view.record.step);
  for (const planner::Cluster& c : view.plan.clusters) {
    if (c.id == cluster) plan.clusters.push_back(c);
  }
  plan.steps.push_back(std::visit([](const auto& step) -> planner::Step { return step; }, view.record.step));
  return plan;
}

// Every object still on the table (the bin's are parked, gone), wherever it lies: `shown` grows
// to hold them, so that objects pushed off the workspace or dropped stay in view.
drawing::Group world_after(const sim::SimWorld& world, planner::Aabb& shown) {
  drawing::Group group{"world", {}, "where physics left the objects after the step", {}};
  int count = 0;
  for (std::size_t i = 0; i < world.object_count(); ++i) {
    if (!world.on_table(i)) continue;
    ++count;
    const std::vector<Vec2> outline = footprint(world, i);
    for (const Vec2 v : outline) shown.expand(v);
    group.shapes.push_back(
        drawing::Polygon{outline, {std::nullopt, 1.0, drawing::Stroke{kWorld, kWorldStroke, false}}, "world-outline"});
    // The disagreements name objects by id; the plan drawing gives ids as tooltips only.
    group.shapes.push_back(drawing::Text{planner::ConvexPolygon::from_points(outline).centroid(), world.object_id(i),
                                         kWorldLabelSize, kWorld, drawing::Anchor::middle, false, true,
                                         "world-label"});
  }
  group.data = {{"objects", std::to_string(count)}};
  return group;
}

std::string caption(const StepView& view, planner::Policy policy, int scene) {
  std::string what;
  if (const auto* push = std::get_if<sim::PushReport>(&view.record.outcome)) {
    what = "push " + view.so_far.object_ids.at(push->object);
  } else {
    const auto& grasp = std::get<sim::GraspReport>(view.record.outcome);
    what = "grasp lifted " + std::to_string(grasp.lifted.size()) + " of " + std::to_string(grasp.expected_count) +
           " expected";
  }
  return std::string(planner::to_string(policy)) + " scene " + std::to_string(scene) + ", trip " +
         std::to_string(view.record.trip) + ", plan step " + std::to_string(view.record.plan_step) + ": " + what +
         "; transported " + std::to_string(view.so_far.transported) + " of " + std::to_string(view.so_far.objects) +
         " so far";
}

void write_file(const std::filesystem::path& file, const char* bytes, std::size_t size) {
  std::ofstream out(file, std::ios::binary);
  out.write(bytes, static_cast<std::streamsize>(size));
  if (!out) throw FrameError("frames: cannot write " + file.string());
}

}  // namespace

drawing::Figure frame_figure(const StepView& view, planner::Policy policy, int scene, const planner::Gripper& gripper) {
  drawing::PlanDrawingOptions options;
  options.notes = {caption(view, policy, scene), kWorldKey};
  for (std::string& d : disagreements(view.record, view.so_far.object_ids)) options.notes.push_back(std::move(d));
  drawing::Group world = world_after(view.world, options.also_show);
  const planner::Scene planned = planned_against(view);
  const planner::Plan plan = executed_step(view);
  drawing::Figure figure = drawing::draw_plan(planned, plan, gripper, options);
  figure.groups.push_back(std::move(world));
  return figure;
}

FrameWriter::FrameWriter(std::filesystem::path directory, planner::Policy policy, int scene, planner::Gripper gripper,
                         FrameFormat format)
    : directory_(std::move(directory)),
      policy_(policy),
      scene_(scene),
      prefix_(std::string(planner::to_string(policy)) + "-scene" + std::to_string(scene)),
      gripper_(gripper),
      format_(format) {
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error) throw FrameError("frames: cannot create " + directory_.string() + ": " + error.message());
}

void FrameWriter::write(const StepView& view) {
  const drawing::Figure figure = frame_figure(view, policy_, scene_, gripper_);
  char name[64];
  std::snprintf(name, sizeof name, "-step%03d.%s", ++frame_, format_ == FrameFormat::png ? "png" : "svg");
  const std::filesystem::path file = directory_ / (prefix_ + name);
  if (format_ == FrameFormat::svg) {
    const std::string svg = drawing::to_svg(figure);
    write_file(file, svg.data(), svg.size());
    return;
  }
  if (!drawing::fits_raster(figure)) {
    throw FrameError("frames: " + file.string() + " would exceed the PNG size limits (" +
                     std::to_string(static_cast<long>(figure.width_px())) + " x " +
                     std::to_string(static_cast<long>(figure.height_px())) + " px): write SVG frames");
  }
  const std::vector<std::uint8_t> png = drawing::to_png(figure);
  write_file(file, reinterpret_cast<const char*>(png.data()), png.size());
}

}  // namespace pushmog::bench
