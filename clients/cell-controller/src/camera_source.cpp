#include "pushmog/cell/hardware.hpp"
#include "pushmog/drivers/camera/camera_uri.hpp"

namespace pushmog::cell {

namespace {

class DriverCamera final : public Camera {
 public:
  explicit DriverCamera(const std::string& uri) : camera_(drivers::camera::open_camera(uri)) {}

  drivers::camera::Frame capture() override {
    try {
      return camera_->capture();
    } catch (const drivers::camera::CameraError& e) {
      throw CellFault(FaultKind::camera, std::string(to_string(e.reason())) + ": " + e.what());
    }
  }

 private:
  std::unique_ptr<drivers::camera::Camera> camera_;
};

}  // namespace

std::unique_ptr<Camera> make_camera(const CellConfig& config) {
  try {
    return std::make_unique<DriverCamera>(config.camera.source);
  } catch (const drivers::camera::CameraError& e) {
    throw CellFault(FaultKind::camera, e.what());
  } catch (const std::invalid_argument& e) {
    throw CellFault(FaultKind::camera, std::string("camera source: ") + e.what());
  }
}

}  // namespace pushmog::cell
