#include "pushmog/bench/svg_frames.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "pushmog/bench/disagreement.hpp"

namespace pushmog::bench {

namespace {

using planner::Vec2;

constexpr double kPixelsPerMetre = 1000.0;
constexpr double kMargin = 0.03;        // m of table shown around the workspace and the bin
constexpr double kCaptionHeight = 90.0; // px under the table for the caption

class Canvas {
 public:
  // Shows the workspace, the bin and whatever lies outside them (dropped objects).
  Canvas(const planner::Workspace& ws, Vec2 bin, const planner::Aabb& objects)
      : min_{std::min({ws.min.x, bin.x, objects.min.x}) - kMargin, std::min({ws.min.y, bin.y, objects.min.y}) - kMargin},
        max_{std::max({ws.max.x, bin.x, objects.max.x}) + kMargin, std::max({ws.max.y, bin.y, objects.max.y}) + kMargin} {}
  double width() const { return (max_.x - min_.x) * kPixelsPerMetre; }
  double height() const { return (max_.y - min_.y) * kPixelsPerMetre; }
  // Table y points up; SVG y points down.
  Vec2 px(Vec2 p) const { return {(p.x - min_.x) * kPixelsPerMetre, (max_.y - p.y) * kPixelsPerMetre}; }
  std::string points(const std::vector<Vec2>& polygon) const {
    std::ostringstream out;
    out.precision(5);
    for (const Vec2 v : polygon) out << px(v).x << ',' << px(v).y << ' ';
    return out.str();
  }

 private:
  Vec2 min_, max_;
};

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

std::vector<Vec2> footprint(const sim::SimWorld& world, std::size_t i) {
  std::vector<Vec2> projected;
  for (const sim::Vec3& v : world.object_vertices(i)) projected.push_back({v.x, v.y});
  return planner::convex_hull(projected).vertices();
}

}  // namespace

FrameWriter::FrameWriter(std::filesystem::path directory, planner::Policy policy, int scene, planner::Gripper gripper)
    : directory_(std::move(directory)),
      prefix_(std::string(planner::to_string(policy)) + "-scene" + std::to_string(scene)),
      gripper_(gripper) {
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error) throw FrameError("frames: cannot create " + directory_.string() + ": " + error.message());
}

void FrameWriter::write(const StepView& view) {
  const sim::SimWorld& world = view.world;
  planner::Aabb everything;
  std::vector<std::vector<Vec2>> outlines(world.object_count());
  for (std::size_t i = 0; i < world.object_count(); ++i) {
    if (!world.on_table(i)) continue;
    outlines[i] = footprint(world, i);
    for (const Vec2 v : outlines[i]) everything.expand(v);
  }
  for (const planner::ConvexPolygon& planned : view.predicted) everything.expand(planned.bounds());
  const Canvas canvas(world.workspace(), world.bin(), everything);
  std::ostringstream svg;
  svg.precision(5);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << canvas.width() << "\" height=\""
      << canvas.height() + kCaptionHeight << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const Vec2 lo = canvas.px({world.workspace().min.x, world.workspace().max.y});
  const Vec2 hi = canvas.px({world.workspace().max.x, world.workspace().min.y});
  svg << "<rect x=\"" << lo.x << "\" y=\"" << lo.y << "\" width=\"" << hi.x - lo.x << "\" height=\"" << hi.y - lo.y
      << "\" fill=\"#f4f1ea\" stroke=\"#999\"/>\n";
  const Vec2 bin = canvas.px(world.bin());
  svg << "<circle cx=\"" << bin.x << "\" cy=\"" << bin.y << "\" r=\"12\" fill=\"none\" stroke=\"#555\"/>\n";

  std::vector<std::size_t> highlighted;
  if (const auto* push = std::get_if<sim::PushReport>(&view.record.outcome)) {
    highlighted.push_back(push->object);
  } else {
    highlighted = std::get<sim::GraspReport>(view.record.outcome).targets;
  }
  for (std::size_t i = 0; i < world.object_count(); ++i) {
    if (!world.on_table(i)) continue;
    const bool focus = std::find(highlighted.begin(), highlighted.end(), i) != highlighted.end();
    const std::vector<Vec2>& outline = outlines[i];
    svg << "<polygon points=\"" << canvas.points(outline) << "\" fill=\"" << (focus ? "#5b8fd9" : "#d9a05b")
        << "\" stroke=\"#333\" stroke-width=\"0.5\"/>\n";
    const Vec2 label = canvas.px(planner::ConvexPolygon::from_points(outline).centroid());
    svg << "<text x=\"" << label.x << "\" y=\"" << label.y + 3.0 << "\" font-size=\"8\" text-anchor=\"middle\">"
        << escape(world.object_id(i)) << "</text>\n";
  }
  for (const planner::ConvexPolygon& planned : view.predicted) {
    svg << "<polygon points=\"" << canvas.points(planned.vertices())
        << "\" fill=\"none\" stroke=\"#333\" stroke-dasharray=\"3,2\" stroke-width=\"0.6\"/>\n";
  }

  const auto pads = [&](const planner::JawPose& pose, const char* colour) {
    for (const planner::ConvexPolygon& pad : planner::pad_polygons(gripper_, pose)) {
      svg << "<polygon points=\"" << canvas.points(pad.vertices()) << "\" fill=\"" << colour
          << "\" fill-opacity=\"0.6\" stroke=\"#000\" stroke-width=\"0.5\"/>\n";
    }
  };
  std::string what;
  if (const auto* push = std::get_if<planner::PushStep>(&view.record.step)) {
    pads({push->start, push->jaw_axis, push->jaw_opening}, "#888");
    pads({push->end, push->jaw_axis, push->jaw_opening}, "#222");
    const Vec2 a = canvas.px(push->start), b = canvas.px(push->end);
    svg << "<line x1=\"" << a.x << "\" y1=\"" << a.y << "\" x2=\"" << b.x << "\" y2=\"" << b.y
        << "\" stroke=\"#c00\" stroke-width=\"1.5\"/>\n";
    what = "push " + view.so_far.object_ids.at(std::get<sim::PushReport>(view.record.outcome).object);
  } else {
    const auto& grasp = std::get<planner::GraspStep>(view.record.step);
    pads({grasp.center, grasp.jaw_axis, grasp.jaw_opening}, "#222");
    const auto& report = std::get<sim::GraspReport>(view.record.outcome);
    what = "grasp: lifted " + std::to_string(report.lifted.size()) + " of " + std::to_string(grasp.expected_count) +
           " predicted";
  }
  double y = canvas.height() + 18.0;
  char heading[160];
  std::snprintf(heading, sizeof heading, "%s  trip %d, plan step %d: %s  (transported %d of %d so far)",
                prefix_.c_str(), view.record.trip, view.record.plan_step, what.c_str(), view.so_far.transported,
                view.so_far.objects);
  svg << "<text x=\"8\" y=\"" << y << "\">" << escape(heading) << "</text>\n";
  for (const std::string& d : disagreements(view.record, view.so_far.object_ids)) {
    y += 16.0;
    svg << "<text x=\"8\" y=\"" << y << "\" fill=\"#b00\">" << escape(d) << "</text>\n";
  }
  svg << "</svg>\n";

  char name[64];
  std::snprintf(name, sizeof name, "-step%03d.svg", ++frame_);
  const std::filesystem::path file = directory_ / (prefix_ + name);
  std::ofstream out(file);
  out << svg.str();
  if (!out) throw FrameError("frames: cannot write " + file.string());
}

}  // namespace pushmog::bench
