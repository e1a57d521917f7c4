// A camera from one configuration string, so that a cell's configuration file can name its
// camera whatever it is:
//   file:table.png?depth=depth.png              one image (replayed once, or looped)
//   dir:/rec/colour?depth=/rec/depth&loop=true  a directory's images in name order
//   pattern:/rec/c%04d.png?depth=/rec/d%04d.png&start=1
//   v4l2:0?width=1280&height=720&fps=30&open_timeout_ms=3000&read_timeout_ms=2000 (or v4l2:/dev/video0)
//   ffmpeg:rtsp://10.0.0.7/stream#open_timeout_ms=3000&read_timeout_ms=2000
//   http://127.0.0.1:8081/snapshot#connect_timeout_ms=500&read_timeout_ms=2000
// Local sources (file, dir, pattern, v4l2) take their options after '?'; URL sources (ffmpeg,
// http, https) after '#', since a '?' belongs to the URL. file, dir and pattern take depth
// and loop, pattern also start.
#pragma once

#include <memory>
#include <string_view>

#include "pushmog/drivers/camera/camera.hpp"

namespace pushmog::drivers::camera {

// Throws std::invalid_argument naming the problem for an unknown scheme, an unknown option or
// a bad option value; CameraError as the source's own constructor does (a missing directory,
// file or device).
std::unique_ptr<Camera> open_camera(std::string_view uri);

}  // namespace pushmog::drivers::camera
