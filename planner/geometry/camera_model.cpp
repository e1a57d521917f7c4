#include "pushmog/planner/camera_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pushmog::planner {
namespace {

Vec3 cross3(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot3(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm3(Vec3 a) { return std::sqrt(dot3(a, a)); }
Vec3 scaled(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
Vec3 minus(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

Matrix3 rows(Vec3 r0, Vec3 r1, Vec3 r2) { return {r0.x, r0.y, r0.z, r1.x, r1.y, r1.z, r2.x, r2.y, r2.z}; }

Matrix3 intrinsic_matrix(const Intrinsics& k) { return {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1}; }

}  // namespace

Matrix3 multiply(const Matrix3& a, const Matrix3& b) {
  Matrix3 out{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        out[static_cast<std::size_t>(r * 3 + c)] +=
            a[static_cast<std::size_t>(r * 3 + k)] * b[static_cast<std::size_t>(k * 3 + c)];
  return out;
}

Vec3 multiply(const Matrix3& m, Vec3 v) {
  return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
          m[6] * v.x + m[7] * v.y + m[8] * v.z};
}

Matrix3 transpose(const Matrix3& m) { return {m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]}; }

Matrix3 inverse(const Matrix3& m) {
  const Matrix3 cofactor_t{m[4] * m[8] - m[5] * m[7], m[2] * m[7] - m[1] * m[8], m[1] * m[5] - m[2] * m[4],
                           m[5] * m[6] - m[3] * m[8], m[0] * m[8] - m[2] * m[6], m[2] * m[3] - m[0] * m[5],
                           m[3] * m[7] - m[4] * m[6], m[1] * m[6] - m[0] * m[7], m[0] * m[4] - m[1] * m[3]};
  const double det = m[0] * cofactor_t[0] + m[1] * cofactor_t[3] + m[2] * cofactor_t[6];
  double scale = 0.0;
  for (double v : m) scale = std::max(scale, std::abs(v));
  if (!std::isfinite(det) || !(scale > 0.0) || std::abs(det) <= 1e-12 * scale * scale * scale) {
    throw std::invalid_argument("matrix is singular");
  }
  Matrix3 out{};
  for (std::size_t i = 0; i < 9; ++i) out[i] = cofactor_t[i] / det;
  return out;
}

std::optional<Vec2> apply_homography(const Matrix3& h, Vec2 p) {
  const Vec3 q = multiply(h, Vec3{p.x, p.y, 1.0});
  if (!(std::abs(q.z) > 1e-15) || !std::isfinite(q.z)) return std::nullopt;
  return Vec2{q.x / q.z, q.y / q.z};
}

Intrinsics nominal_intrinsics(int width, int height) {
  const double half_fov = 35.0 * std::numbers::pi / 180.0;
  const double f = 0.5 * width / std::tan(half_fov);
  return {f, f, 0.5 * width, 0.5 * height};
}

Vec3 CameraModel::centre() const {
  // C = -R^T t
  const Vec3 c = multiply(transpose(pose.rotation), pose.translation);
  return {-c.x, -c.y, -c.z};
}

double CameraModel::depth_of(Vec3 table_point) const {
  const Matrix3& r = pose.rotation;
  return r[6] * table_point.x + r[7] * table_point.y + r[8] * table_point.z + pose.translation.z;
}

std::optional<Vec2> CameraModel::project(Vec3 table_point) const {
  const Vec3 c = multiply(pose.rotation, table_point);
  const Vec3 x{c.x + pose.translation.x, c.y + pose.translation.y, c.z + pose.translation.z};
  if (!(x.z > 1e-9)) return std::nullopt;
  return Vec2{intrinsics.fx * x.x / x.z + intrinsics.cx, intrinsics.fy * x.y / x.z + intrinsics.cy};
}

Matrix3 CameraModel::plane_to_image(double z) const {
  // A plane point (x, y, z) in camera coordinates is R [x y 0]^T + (R e3 z + t): the columns
  // are r1, r2 and r3 z + t.
  const Matrix3& r = pose.rotation;
  const Vec3 t = pose.translation;
  const Matrix3 extrinsic{r[0], r[1], r[2] * z + t.x, r[3], r[4], r[5] * z + t.y, r[6], r[7], r[8] * z + t.z};
  return multiply(intrinsic_matrix(intrinsics), extrinsic);
}

CameraModel camera_looking_at(const Intrinsics& intrinsics, Vec3 eye, Vec3 target) {
  const Vec3 view = minus(target, eye);
  const double length = norm3(view);
  if (!(length > 1e-9)) throw std::invalid_argument("camera eye and target coincide");
  const Vec3 forward = scaled(view, 1.0 / length);
  // Image x along table +x: the right axis is +x with its component along the view removed.
  const Vec3 x_axis{1.0, 0.0, 0.0};
  Vec3 right = minus(x_axis, scaled(forward, dot3(x_axis, forward)));
  const double right_length = norm3(right);
  if (!(right_length > 1e-6)) throw std::invalid_argument("camera view is parallel to the table's x axis");
  right = scaled(right, 1.0 / right_length);
  const Vec3 down = cross3(forward, right);
  CameraModel camera;
  camera.intrinsics = intrinsics;
  camera.pose.rotation = rows(right, down, forward);
  const Vec3 t = multiply(camera.pose.rotation, eye);
  camera.pose.translation = {-t.x, -t.y, -t.z};
  return camera;
}

CameraPose pose_from_homography(const Matrix3& table_to_image, const Intrinsics& intrinsics) {
  const Matrix3 m = multiply(inverse(intrinsic_matrix(intrinsics)), table_to_image);
  Vec3 r1{m[0], m[3], m[6]};
  Vec3 r2{m[1], m[4], m[7]};
  Vec3 t{m[2], m[5], m[8]};
  const double n1 = norm3(r1), n2 = norm3(r2);
  if (!(n1 > 0.0) || !(n2 > 0.0) || !std::isfinite(n1 + n2)) throw std::invalid_argument("homography is singular");
  double lambda = 2.0 / (n1 + n2);
  // The table must lie in front of the camera.
  if (t.z < 0.0) lambda = -lambda;
  r1 = scaled(r1, lambda);
  r2 = scaled(r2, lambda);
  t = scaled(t, lambda);
  if (!(t.z > 0.0)) throw std::invalid_argument("homography puts the table behind the camera");
  // Nearest rotation to [r1 r2 r1xr2]: orthonormalise the pair symmetrically.
  const Vec3 a = scaled(minus(r1, r2), 1.0), b{r1.x + r2.x, r1.y + r2.y, r1.z + r2.z};
  const Vec3 an = scaled(a, 1.0 / norm3(a)), bn = scaled(b, 1.0 / norm3(b));
  const double s = 1.0 / std::sqrt(2.0);
  const Vec3 q1{(bn.x + an.x) * s, (bn.y + an.y) * s, (bn.z + an.z) * s};
  const Vec3 q2{(bn.x - an.x) * s, (bn.y - an.y) * s, (bn.z - an.z) * s};
  const Vec3 q3 = cross3(q1, q2);
  CameraPose pose;
  pose.rotation = {q1.x, q2.x, q3.x, q1.y, q2.y, q3.y, q1.z, q2.z, q3.z};
  pose.translation = t;
  return pose;
}

}  // namespace pushmog::planner
