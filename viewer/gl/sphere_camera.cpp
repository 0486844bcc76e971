#include "gl/sphere_camera.h"

#include <algorithm>
#include <cmath>

namespace sss::gl {
namespace {

double degrees(double radians) { return radians * (180.0 / M_PI); }
double radians(double degrees) { return degrees * (M_PI / 180.0); }

Vec3 normalised(const Vec3& v) {
  const double n = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return n > 0 ? Vec3{v.x / n, v.y / n, v.z / n} : Vec3{0, 0, 1};
}

// a · b for row-major 3×3 matrices.
std::array<double, 9> product(const std::array<double, 9>& a, const std::array<double, 9>& b) {
  std::array<double, 9> c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return c;
}

// Rodrigues: the rotation by `angle` about the unit `axis`.
std::array<double, 9> rotation(const Vec3& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), v = 1 - c;
  const double x = axis.x, y = axis.y, z = axis.z;
  return {c + x * x * v,     x * y * v - z * s, x * z * v + y * s,
          y * x * v + z * s, c + y * y * v,     y * z * v - x * s,
          z * x * v - y * s, z * y * v + x * s, c + z * z * v};
}

// Gram–Schmidt on the columns: thousands of small drags must not shear the view.
void orthonormalise(std::array<double, 9>& m) {
  Vec3 x = normalised({m[0], m[3], m[6]}), y{m[1], m[4], m[7]};
  const double d = x.x * y.x + x.y * y.y + x.z * y.z;
  y = normalised({y.x - d * x.x, y.y - d * x.y, y.z - d * x.z});
  const Vec3 z{x.y * y.z - x.z * y.y, x.z * y.x - x.x * y.z, x.x * y.y - x.y * y.x};
  m = {x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z};
}

}  // namespace

bool SphereCamera::home_orientation() const {
  return rotation_ == std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1};
}

Vec3 SphereCamera::to_camera(const Vec3& w) const {  // the transpose
  const auto& m = rotation_;
  return {m[0] * w.x + m[3] * w.y + m[6] * w.z, m[1] * w.x + m[4] * w.y + m[7] * w.z,
          m[2] * w.x + m[5] * w.y + m[8] * w.z};
}

Vec3 SphereCamera::to_world(const Vec3& c) const {
  const auto& m = rotation_;
  return {m[0] * c.x + m[1] * c.y + m[2] * c.z, m[3] * c.x + m[4] * c.y + m[5] * c.z,
          m[6] * c.x + m[7] * c.y + m[8] * c.z};
}

double SphereCamera::radii_per_pixel(double width, double height) const {
  return 2.0 / (kFill * zoom * std::min(width, height));
}

std::array<double, 2> SphereCamera::image_point(double px, double py, double width,
                                                double height) const {
  const double k = radii_per_pixel(width, height);
  return {centre[0] + (px - 0.5 * width) * k, centre[1] - (py - 0.5 * height) * k};
}

void SphereCamera::orbit(double dx_px, double dy_px, double width, double height) {
  const double k = radii_per_pixel(width, height);
  const Vec3 drag{dx_px * k, -dy_px * k, 0};  // camera coordinates, y up
  const double angle = std::hypot(drag.x, drag.y);
  if (!(angle > 0)) return;
  // The sphere turns about z × drag, carrying its front towards the drag. In camera
  // coordinates the world then maps through S·Cᵀ, so the camera becomes C·Sᵀ.
  const std::array<double, 9> s = rotation(Vec3{-drag.y / angle, drag.x / angle, 0}, angle);
  const std::array<double, 9> s_transposed = {s[0], s[3], s[6], s[1], s[4], s[7], s[2], s[5], s[8]};
  rotation_ = product(rotation_, s_transposed);
  orthonormalise(rotation_);
}

void SphereCamera::zoom_about(double factor, double px, double py, double width, double height) {
  const std::array<double, 2> fixed = image_point(px, py, width, height);
  const double before = zoom;
  zoom = std::clamp(zoom * factor, kZoomMin, kZoomMax);
  const double f = before / zoom;  // the image plane's scale change about `fixed`
  for (int i = 0; i < 2; ++i) centre[i] = std::clamp(fixed[i] + (centre[i] - fixed[i]) * f, -1.5, 1.5);
}

void SphereCamera::frame_cap(double theta_rad) {
  reset();
  const double extent = std::sin(std::min(std::max(theta_rad, 1e-9), 0.5 * M_PI));
  zoom = std::clamp(1 / extent, 1.0, kZoomMax);
}

Vec3 SphereCamera::normal_through(const std::array<double, 2>& q) {
  const double r = std::hypot(q[0], q[1]);
  if (r <= 1) return {q[0], q[1], std::sqrt(std::max(0.0, 1 - r * r))};
  const double polar = std::min(M_PI, 0.5 * M_PI * r);  // over the rim: π/2 at r = 1, π at 2
  return {std::sin(polar) * q[0] / r, std::sin(polar) * q[1] / r, std::cos(polar)};
}

Vec3 light_direction(double polar_deg, double azimuth_deg) {
  const double p = radians(polar_deg), a = radians(azimuth_deg);
  return {std::sin(p) * std::sin(a), std::sin(p) * std::cos(a), std::cos(p)};
}

void light_angles(const Vec3& d, double* polar_deg, double* azimuth_deg) {
  *polar_deg = degrees(std::atan2(std::hypot(d.x, d.y), d.z));
  *azimuth_deg = std::hypot(d.x, d.y) > 0 ? degrees(std::atan2(d.x, d.y)) : 0.0;
}

void SphereCamera::set_orientation(const std::array<double, 9>& r) {
  // Gram–Schmidt on the columns (the camera's x and y in world coordinates), z = x × y.
  double x[3] = {r[0], r[3], r[6]}, y[3] = {r[1], r[4], r[7]};
  const double nx = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  if (!(nx > 0)) return;
  for (double& v : x) v /= nx;
  const double d = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  for (int i = 0; i < 3; ++i) y[i] -= d * x[i];
  const double ny = std::sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
  if (!(ny > 0)) return;
  for (double& v : y) v /= ny;
  const double z[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  rotation_ = {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
}

}  // namespace sss::gl
