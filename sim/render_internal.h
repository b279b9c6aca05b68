#pragma once
// Private to sim/render*.cpp: the unit meshes of the offscreen renderer (render_mesh.cpp) that its OpenGL context
// (render_context.cpp) compiles into display lists, and the checks shared with the video encoder.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "walkrun/sim/render.h"

namespace walkrun::render_internal {

// Tessellations of spheres and cylinders, by sides around the axis (spheres have half as many latitude bands);
// each shape gets the coarsest whose outline lies within kOutlineTolPx of the true one (render.h).
constexpr std::array<int, 5> kSides = {12, 24, 48, 96, 192};
constexpr double kOutlineTolPx = 0.25;

// Unit meshes as flat triangle lists (three vertices each), every vertex on the true surface: the box
// [-1/2, 1/2]³, the unit sphere, the cylinder of radius 1 from z = -1/2 to 1/2. Winding does not matter (the
// normals are made outward, UnitMesh).
using Mesh = std::vector<Eigen::Vector3d>;

// A unit mesh with one outward normal per triangle and `inner`, the least distance of a face plane from the centre
// (sphere) or from the axis (cylinder sides, the faces with horizontal normals): the outline shrinks by at most
// 1 − inner times the radius.
struct UnitMesh {
  Mesh vertices;
  std::vector<Eigen::Vector3d> normals;
  double inner = 1.0;
};

struct UnitMeshes {
  UnitMesh box;
  std::array<UnitMesh, kSides.size()> spheres, cylinders;  // by kSides
};

// Built once per process (thread-safe initialisation), shared by all renderers.
const UnitMeshes& unit_meshes();

// The coarsest tessellation whose outline lies within kOutlineTolPx of the true one at this radius on screen
// (the finest beyond).
std::size_t pick_level(const std::array<UnitMesh, kSides.size()>& levels, double radius_px);

inline bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

// The diagonal scale taking the unit mesh to the shape's dimensions.
Eigen::Vector3d mesh_scale(const RenderShape& s, std::size_t index);

}  // namespace walkrun::render_internal
