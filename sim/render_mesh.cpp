// The offscreen renderer's unit meshes: box, spheres and cylinders as flat triangle lists with outward normals,
// at the tessellation levels of kSides, the level a shape's size on screen needs, and a shape's scale.
#include "render_internal.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <string>

#include "walkrun/core/scenario.h"  // format_number
#include "walkrun/core/format.h"

namespace walkrun::render_internal {

namespace {

void add_quad(Mesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
              const Eigen::Vector3d& d) {
  m.insert(m.end(), {a, b, c, a, c, d});
}

Mesh make_box() {
  Mesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (const double side : {-0.5, 0.5}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      std::array<Eigen::Vector3d, 4> q;
      const double cu[4] = {-0.5, 0.5, 0.5, -0.5}, cv[4] = {-0.5, -0.5, 0.5, 0.5};
      for (int k = 0; k < 4; ++k) {
        q[k][axis] = side;
        q[k][u] = cu[k];
        q[k][v] = cv[k];
      }
      add_quad(m, q[0], q[1], q[2], q[3]);
    }
  return m;
}

Eigen::Vector3d ring_point(int i, int sides, double radius, double z) {
  const double phi = 2.0 * std::numbers::pi * i / sides;
  return {radius * std::cos(phi), radius * std::sin(phi), z};
}

Mesh make_sphere(int sides) {
  Mesh m;
  const int stacks = sides / 2;
  auto point = [&](int i, int k) {  // slice i, ring k (0 = north pole … stacks = south pole)
    const double theta = std::numbers::pi * k / stacks;
    return ring_point(i, sides, std::sin(theta), std::cos(theta));
  };
  const Eigen::Vector3d north = Eigen::Vector3d::UnitZ(), south = -Eigen::Vector3d::UnitZ();
  for (int i = 0; i < sides; ++i) {
    m.insert(m.end(), {north, point(i, 1), point(i + 1, 1)});
    for (int k = 1; k + 1 < stacks; ++k)
      add_quad(m, point(i, k), point(i, k + 1), point(i + 1, k + 1), point(i + 1, k));
    m.insert(m.end(), {south, point(i + 1, stacks - 1), point(i, stacks - 1)});
  }
  return m;
}

Mesh make_cylinder(int sides) {
  Mesh m;
  const Eigen::Vector3d top{0, 0, 0.5}, bottom{0, 0, -0.5};
  for (int i = 0; i < sides; ++i) {
    const Eigen::Vector3d b0 = ring_point(i, sides, 1, -0.5), b1 = ring_point(i + 1, sides, 1, -0.5);
    const Eigen::Vector3d t0 = ring_point(i, sides, 1, 0.5), t1 = ring_point(i + 1, sides, 1, 0.5);
    add_quad(m, b0, b1, t1, t0);
    m.insert(m.end(), {top, t0, t1});
    m.insert(m.end(), {bottom, b1, b0});
  }
  return m;
}

UnitMesh with_normals(Mesh mesh, bool radial_only) {
  UnitMesh u;
  for (std::size_t i = 0; i + 2 < mesh.size(); i += 3) {
    const Eigen::Vector3d &a = mesh[i], &b = mesh[i + 1], &c = mesh[i + 2];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0)) continue;  // degenerate
    n.normalize();
    if (n.dot(a + b + c) < 0.0) n = -n;  // outward: the meshes are convex around the origin
    if (!radial_only || std::abs(n.z()) < 0.5) u.inner = std::min(u.inner, n.dot(a));
    u.vertices.insert(u.vertices.end(), {a, b, c});
    u.normals.push_back(n);
  }
  return u;
}

}  // namespace

const UnitMeshes& unit_meshes() {
  static const UnitMeshes meshes = [] {
    UnitMeshes m;
    m.box = with_normals(make_box(), false);
    for (std::size_t k = 0; k < kSides.size(); ++k) {
      m.spheres[k] = with_normals(make_sphere(kSides[k]), false);
      m.cylinders[k] = with_normals(make_cylinder(kSides[k]), true);
    }
    return m;
  }();
  return meshes;
}

std::size_t pick_level(const std::array<UnitMesh, kSides.size()>& levels, double radius_px) {
  for (std::size_t k = 0; k < levels.size(); ++k)
    if (radius_px * (1.0 - levels[k].inner) <= kOutlineTolPx) return k;
  return levels.size() - 1;
}

Eigen::Vector3d mesh_scale(const RenderShape& s, std::size_t index) {
  const Eigen::Vector3d& d = s.size;
  const auto fail = [&](const char* expected, const std::string& got) {
    throw std::invalid_argument("render: shape " + std::to_string(index) + ": expected " + expected + ", got " + got);
  };
  switch (s.kind) {
    case RenderShape::Kind::box:
      if (!positive_finite(d.x()) || !positive_finite(d.y()) || !positive_finite(d.z()))
        fail("positive finite box extents",
             format_number(d.x()) + " x " + format_number(d.y()) + " x " + format_number(d.z()));
      return d;
    case RenderShape::Kind::sphere:
      if (!positive_finite(d.x())) fail("a positive finite sphere radius size.x()", format_number(d.x()));
      return Eigen::Vector3d::Constant(d.x());
    case RenderShape::Kind::cylinder:
      if (!positive_finite(d.x()) || !positive_finite(d.z()))
        fail("a positive finite cylinder radius size.x() and length size.z()",
             format_number(d.x()) + " and " + format_number(d.z()));
      return {d.x(), d.x(), d.z()};
  }
  fail("a box, sphere or cylinder", "kind " + std::to_string(static_cast<int>(s.kind)));
  return d;  // not reached
}

}  // namespace walkrun::render_internal
