// The simulated camera: a scene drawn as a pinhole camera over the table would see it, for the
// perception tests and the closed loop. Objects are vertical prisms (footprint on the table, top
// face at their height), the calibration markers lie flat on the table with a white quiet zone,
// and the picture has what a real one has: perspective, a lighting gradient and vignette,
// Lambertian walls, soft shadows, optical blur and sensor noise. The geometry is exact: every
// face is the true projection of its 3D polygon (visibility by a z-buffer), sampled at pixel
// centres at a supersampled resolution and averaged down, so edges are anti-aliased without bias.
//
// Pixel coordinates are OpenCV's: pixel (i, j)'s centre is at image point (i, j), which is what
// CameraModel::project returns and what cv::aruco::detectMarkers reports.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "pushmog/planner/camera_model.hpp"
#include "pushmog/planner/perception.hpp"
#include "pushmog/planner/scene.hpp"

namespace pushmog::sim {

using Bgr = std::array<std::uint8_t, 3>;

struct RenderSettings {
  // Pixels: 1-8192 each, and width * height * supersampling^2 at most 2^26 samples.
  int width = 1280;
  int height = 720;
  std::optional<planner::Intrinsics> intrinsics;  // default nominal_intrinsics(width, height)
  // The whole camera; when set, intrinsics, mm_per_pixel and the tilt are not used. Its centre
  // must be above the table.
  std::optional<planner::CameraModel> camera;
  // The default camera looks at the workspace's centre from fx * mm_per_pixel / 1000 above it, so
  // that one pixel is this many millimetres on the table under an untilted camera.
  double mm_per_pixel = 1.0;
  // The eye moves sideways by height * tan(tilt) toward tilt_direction (radians, from table +x)
  // at the same height, still looking at the workspace's centre. |tilt| < pi/2.
  double tilt = 0.0;
  double tilt_direction = 0.0;
  std::optional<perception::MarkerLayout> markers;  // default default_marker_layout(workspace)

  // Surface colours as seen at the workspace's centre under full light.
  Bgr table_colour{185, 190, 195};
  Bgr paper_colour{225, 227, 228};  // the markers' white cells and quiet zone
  Bgr ink_colour{28, 28, 30};       // the markers' black cells
  // Brightness varies linearly across the workspace by +-light_gradient / 2, brighter toward the
  // light's side (along table +x when the light is straight overhead) and level beyond twice the
  // workspace's half-extent, and falls off toward the image corners by the vignette fraction
  // (quadratically in the distance from the principal point). light_gradient in [0, 2),
  // vignette in [0, 1).
  double light_gradient = 0.25;
  double vignette = 0.08;
  // Toward the light (any length, z > 0). Horizontal faces (table, tops) get full light; a wall
  // with outward normal n gets (ambient + (1 - ambient) max(0, n.l)) / (ambient + (1 - ambient) l_z)
  // of it: with the defaults 0.41 (facing away from the light) to 0.63 (facing it), so walls are
  // always clearly darker than their top. ambient in [0, 1].
  planner::Vec3 light_direction{0.3, 0.2, 1.0};
  double ambient = 0.4;
  // Shadows fall on the table only (not on other objects): the prism's shadow along the light,
  // darkened by this fraction ([0, 1]), its edge blurred by a Gaussian of shadow_softness metres
  // ([0, 0.05]).
  double shadow_strength = 0.3;
  double shadow_softness = 0.003;
  double blur_sigma = 0.6;   // pixels ([0, 50]), Gaussian optical blur, before the noise
  double noise_sigma = 2.5;  // grey levels, Gaussian, independent per channel and pixel
  int supersampling = 3;     // samples per pixel along each axis, 1-8
  std::uint64_t seed = 1;    // the noise and the default colours are a function of it

  bool depth = false;
  double depth_scale = 0.001;  // metres per depth unit (millimetres)
  double depth_noise = 0.001;  // metres, Gaussian

  // Per object, in scene order; empty: a palette of distinct saturated colours, hues spread
  // so that objects with adjacent indices differ, HSV saturation 0.45-0.9 and value 0.55-0.85.
  std::vector<Bgr> colours;
};

struct Rendering {
  perception::ColourImage colour;
  // Distance along the optical axis of the surface at each pixel centre; 0 where the pixel sees
  // no table (above the horizon) or the distance does not fit the 16 bits.
  std::optional<perception::DepthImage> depth;
  planner::CameraModel camera;
  std::vector<Bgr> colours;         // the object colours used
  perception::MarkerLayout markers; // the markers drawn
  // Whether the workspace (up to the tallest object's height) and every marker with its quiet
  // zone lie inside the image. Nothing is refused when they do not: a camera may crop on purpose.
  bool everything_in_view = true;
};

// Throws std::invalid_argument for bad settings: non-positive or oversized dimensions, a
// non-finite or out-of-range value, a camera at or below the table, colours of another count
// than the objects, an unknown marker dictionary or a marker id outside it.
Rendering render_scene(const planner::Scene& scene, const RenderSettings& settings = {});

}  // namespace pushmog::sim
