// A pinhole camera over the table: how table points (metres, z up) land on image pixels.
// Perception and the camera renderer share it, so that what the renderer draws and what
// perception inverts are the same model. Plain double-precision code: no OpenCV here.
#pragma once

#include <array>
#include <optional>

#include "pushmog/planner/geometry.hpp"

namespace pushmog::planner {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// Row-major 3x3 matrix: rotations and plane homographies.
using Matrix3 = std::array<double, 9>;

Matrix3 multiply(const Matrix3& a, const Matrix3& b);
Vec3 multiply(const Matrix3& m, Vec3 v);
Matrix3 transpose(const Matrix3& m);
// Throws std::invalid_argument for a singular (or non-finite) matrix.
Matrix3 inverse(const Matrix3& m);
// The homography applied to a point; nullopt when the point maps to infinity.
std::optional<Vec2> apply_homography(const Matrix3& h, Vec2 p);

// Pixels; (cx, cy) is the principal point. No lens distortion: images are undistorted.
struct Intrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

// The intrinsics assumed when none are given: square pixels, principal point at the image
// centre and a 70 degree horizontal field of view (an RGB-D camera's colour stream, such as
// the paper's RealSense L515).
Intrinsics nominal_intrinsics(int width, int height);

// Table frame to camera frame, X_camera = rotation * X_table + translation, with OpenCV's
// camera axes (x right, y down, z along the view).
struct CameraPose {
  Matrix3 rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 translation;
};

struct CameraModel {
  Intrinsics intrinsics;
  CameraPose pose;

  // The centre of projection in the table frame.
  Vec3 centre() const;
  // The pixel a table point projects to; nullopt for a point at or behind the camera.
  std::optional<Vec2> project(Vec3 table_point) const;
  // The homography from the plane at height z (table x, y) to pixels.
  Matrix3 plane_to_image(double z) const;
  // The depth (distance along the optical axis) of a table point.
  double depth_of(Vec3 table_point) const;
};

// A camera at `eye` looking at `target` (both in the table frame), rolled so that image x runs
// along the table's +x as far as the view allows. Throws std::invalid_argument when eye and
// target coincide or the view is parallel to the table's x axis.
CameraModel camera_looking_at(const Intrinsics& intrinsics, Vec3 eye, Vec3 target);

// The camera pose that makes `table_to_image` (the table plane's homography to pixels, up to
// scale) with these intrinsics: the plane-pose decomposition, re-orthonormalised. Throws
// std::invalid_argument when the homography is singular or puts the table behind the camera.
CameraPose pose_from_homography(const Matrix3& table_to_image, const Intrinsics& intrinsics);

}  // namespace pushmog::planner
