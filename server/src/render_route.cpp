#include "render_route.hpp"

#include <charconv>
#include <cmath>

#include "deadline.hpp"
#include "pushmog/api/render_request.hpp"
#include "pushmog/drawing/figure_writers.hpp"
#include "pushmog/drawing/plan_drawing.hpp"
#include "pushmog/planner/policy.hpp"
#include "pushmog/server/problem.hpp"

namespace pushmog::server {
namespace {

constexpr double kMinPixelsPerMetre = 100.0;
constexpr double kMaxPixelsPerMetre = 5000.0;

// The q value Accept gives `type` (1 when listed without one), 0 when absent. image/* and */*
// count for both formats, so that only an explicit preference picks one.
double quality(std::string_view accept, std::string_view type) {
  double best = 0.0;
  while (!accept.empty()) {
    const std::size_t comma = accept.find(',');
    std::string_view item = accept.substr(0, comma);
    accept.remove_prefix(comma == std::string_view::npos ? accept.size() : comma + 1);
    const std::size_t semicolon = item.find(';');
    std::string_view range = item.substr(0, semicolon);
    while (!range.empty() && range.front() == ' ') range.remove_prefix(1);
    while (!range.empty() && range.back() == ' ') range.remove_suffix(1);
    if (range != type) continue;
    double q = 1.0;
    if (semicolon != std::string_view::npos) {
      const std::size_t at = item.find("q=", semicolon);
      if (at != std::string_view::npos) {
        const std::string_view digits = item.substr(at + 2);
        if (std::from_chars(digits.data(), digits.data() + digits.size(), q).ec != std::errc()) q = 0.0;
      }
    }
    best = std::max(best, q);
  }
  return best;
}

}  // namespace

RenderQuery parse_render_query(const std::optional<std::string>& format,
                               const std::optional<std::string>& pixels_per_metre, std::string_view accept) {
  RenderQuery query;
  if (format) {
    if (*format == "png") {
      query.format = RenderFormat::png;
    } else if (*format != "svg") {
      throw BadQueryParameter("format", "must be \"svg\" or \"png\"");
    }
  } else if (quality(accept, "image/png") > quality(accept, "image/svg+xml")) {
    query.format = RenderFormat::png;
  }
  if (pixels_per_metre) {
    const std::string& text = *pixels_per_metre;
    double value = 0.0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || !(value >= kMinPixelsPerMetre) ||
        !(value <= kMaxPixelsPerMetre)) {
      throw BadQueryParameter("pixels_per_metre", "must be a number in [100, 5000]");
    }
    query.pixels_per_metre = value;
  }
  return query;
}

Picture answer_render(std::string_view body, const RenderQuery& query, const api::Limits& limits, Received received) {
  const api::RenderRequest request = api::parse_render_request(parse_object(body, limits), limits);
  const Deadline deadline(request.scene.deadline, received);
  deadline.check();
  const planner::Plan plan = request.plan ? *request.plan
                                          : planner::make_plan(request.scene.scene, request.scene.options,
                                                               deadline.interrupt());
  deadline.check();
  drawing::PlanDrawingOptions options;
  options.pixels_per_metre = query.pixels_per_metre;
  const drawing::Figure figure =
      drawing::draw_plan(request.scene.scene, plan, request.scene.options.gripper, options);
  Picture picture;
  if (query.format == RenderFormat::svg) {
    picture = {drawing::to_svg(figure), "image/svg+xml; charset=utf-8"};
  } else {
    if (!drawing::fits_raster(figure)) {
      throw BadQueryParameter("pixels_per_metre",
                              "the picture would be " + std::to_string(std::lround(figure.width_px())) + " x " +
                                  std::to_string(std::lround(figure.height_px())) +
                                  " pixels, over 8192 a side or 32 million in all: ask for fewer");
    }
    const std::vector<std::uint8_t> png = drawing::to_png(figure);
    picture = {std::string(png.begin(), png.end()), "image/png"};
  }
  deadline.check();
  return picture;
}

}  // namespace pushmog::server
