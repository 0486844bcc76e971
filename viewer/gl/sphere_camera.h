// The shaded sphere's camera: orthographic, looking at the centre of the unit sphere from
// any direction (orbit), framing any part of the disk (zoom about a point), and mapping
// viewport pixels to the image plane and to surface normals. Plain math, no GL.
//
// World coordinates are fixed to the sphere and equal the camera's at home: x right, y up,
// z towards the viewer. The pencil beam enters at the world +z pole (along −z); a light's
// direction is given in world coordinates, so orbiting moves the view, not the light.
#pragma once

#include <array>

namespace sss::gl {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

class SphereCamera {
 public:
  // The sphere's diameter over the viewport's short side at zoom 1 (the whole sphere).
  static constexpr float kFill = 0.92f;
  static constexpr double kZoomMin = 0.5, kZoomMax = 1e5;

  // 1: the whole sphere; z: the short side spans 2/(kFill z) sphere radii.
  double zoom = 1;
  // The image-plane point at the viewport centre, in sphere radii (camera x right, y up).
  std::array<double, 2> centre = {0, 0};

  // The paper's view along the beam: orientation the identity (zoom and centre aside).
  bool home_orientation() const;
  Vec3 to_camera(const Vec3& world) const;
  Vec3 to_world(const Vec3& camera) const;

  // Viewport pixel (x right, y down from the top left, as ImGui) to the image plane.
  std::array<double, 2> image_point(double px, double py, double width, double height) const;
  double radii_per_pixel(double width, double height) const;

  // Turns the sphere under a drag of (dx, dy) pixels (y down) about its centre, a radian
  // per sphere radius dragged on screen: the surface under the cursor follows it.
  void orbit(double dx_px, double dy_px, double width, double height);
  // Multiplies the zoom by `factor`, keeping the image point under pixel (px, py) in place.
  void zoom_about(double factor, double px, double py, double width, double height);
  // Home orientation framing the cap within `theta_rad` of the view axis so that it fills
  // the view as the whole sphere does at zoom 1 (the whole sphere from θ ≥ 90°).
  void frame_cap(double theta_rad);
  void reset() { *this = SphereCamera{}; }

  // The outward normal (camera coordinates) seen at image point q. Off the disk the map
  // continues over the rim onto the far side (|q| = 1 the rim, 2 the far pole), so that a
  // drag can put a light anywhere.
  static Vec3 normal_through(const std::array<double, 2>& q);

 // The orientation, for sessions (row-major camera-to-world); set_orientation re-orthonormalises.
  const std::array<double, 9>& orientation() const { return rotation_; }
  void set_orientation(const std::array<double, 9>& r);

 private:
  // Camera-to-world rotation, row-major: its columns are the camera's x, y, z in world
  // coordinates.
  std::array<double, 9> rotation_ = {1, 0, 0, 0, 1, 0, 0, 0, 1};
};

// The direction towards a light at `polar_deg` from the world +z axis (the home view
// direction) and `azimuth_deg` about it, 0 towards world +y (the home top), 90 towards +x.
Vec3 light_direction(double polar_deg, double azimuth_deg);
// The inverse: angles of a (not necessarily unit) direction, azimuth in (−180, 180].
void light_angles(const Vec3& direction, double* polar_deg, double* azimuth_deg);

}  // namespace sss::gl
