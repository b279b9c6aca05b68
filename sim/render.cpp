#include "walkrun/sim/render.h"

#include "walkrun/core/scenario.h"  // format_number

#include <GL/gl.h>
#include <GL/osmesa.h>
#include <png.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <system_error>

extern char** environ;  // POSIX: the process environment, passed on to ffmpeg

namespace walkrun {

namespace {

// Tessellations of spheres and cylinders, by sides around the axis (spheres have half as many latitude bands);
// each shape gets the coarsest whose outline lies within kOutlineTolPx of the true one (render.h).
constexpr std::array<int, 5> kSides = {12, 24, 48, 96, 192};
constexpr double kOutlineTolPx = 0.25;
constexpr double kTile = 0.25;    // floor tile edge (m)
constexpr int kFloorTexels = 64;  // floor texture: 2 × 2 tiles of 32 × 32 texels, repeated
constexpr std::uint8_t kLightTile = 200, kDarkTile = 150;

// Shortest round-trip form independent of the C locale (for ffmpeg's command line; messages use format_number).
std::string c_locale_number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Unit meshes as flat triangle lists (three vertices each), every vertex on the true surface: the box
// [-1/2, 1/2]³, the unit sphere, the cylinder of radius 1 from z = -1/2 to 1/2. Winding does not matter (the
// normals are made outward, UnitMesh).
using Mesh = std::vector<Eigen::Vector3d>;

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

// A unit mesh with one outward normal per triangle and `inner`, the least distance of a face plane from the centre
// (sphere) or from the axis (cylinder sides, the faces with horizontal normals): the outline shrinks by at most
// 1 − inner times the radius.
struct UnitMesh {
  Mesh vertices;
  std::vector<Eigen::Vector3d> normals;
  double inner = 1.0;
};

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

struct UnitMeshes {
  UnitMesh box;
  std::array<UnitMesh, kSides.size()> spheres, cylinders;  // by kSides
};

// Built once per process (thread-safe initialisation), shared by all renderers.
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

// The coarsest tessellation whose outline lies within kOutlineTolPx of the true one at this radius on screen
// (the finest beyond).
std::size_t pick_level(const std::array<UnitMesh, kSides.size()>& levels, double radius_px) {
  for (std::size_t k = 0; k < levels.size(); ++k)
    if (radius_px * (1.0 - levels[k].inner) <= kOutlineTolPx) return k;
  return levels.size() - 1;
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

// The diagonal scale taking the unit mesh to the shape's dimensions.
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

std::uint8_t to_byte(float c) {
  return static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(std::isfinite(c) ? c : 0.0f, 0.0f, 1.0f)));
}

void check_image(const Image& im, const char* who) {
  if (im.width < 0 || im.height < 0 ||
      im.rgb.size() != static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 3u)
    throw std::invalid_argument(std::string(who) + ": expected an image with rgb.size() = width * height * 3, got " +
                                std::to_string(im.width) + " x " + std::to_string(im.height) + " with " +
                                std::to_string(im.rgb.size()) + " bytes");
}

// gluPerspective and gluLookAt, column-major as glLoadMatrixd takes them.
Eigen::Matrix4d perspective(double fovy_deg, double aspect, double near, double far) {
  const double f = 1.0 / std::tan(0.5 * fovy_deg * std::numbers::pi / 180.0);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = f / aspect;
  p(1, 1) = f;
  p(2, 2) = (far + near) / (near - far);
  p(2, 3) = 2.0 * far * near / (near - far);
  p(3, 2) = -1.0;
  return p;
}

Eigen::Matrix4d look_at(const RenderCamera& c) {
  const Eigen::Vector3d f = (c.target - c.eye).normalized();
  const Eigen::Vector3d s = f.cross(c.up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d v = Eigen::Matrix4d::Identity();
  v.block<1, 3>(0, 0) = s.transpose();
  v.block<1, 3>(1, 0) = u.transpose();
  v.block<1, 3>(2, 0) = -f.transpose();
  v(0, 3) = -s.dot(c.eye);
  v(1, 3) = -u.dot(c.eye);
  v(2, 3) = f.dot(c.eye);
  return v;
}

void check_camera(const RenderCamera& c) {
  const auto fail = [](const std::string& expected, const std::string& got) {
    throw std::invalid_argument("render: camera: expected " + expected + ", got " + got);
  };
  if (!c.eye.allFinite() || !c.target.allFinite() || !c.up.allFinite())
    fail("finite eye, target and up", "a non-finite component");
  const double dist = (c.target - c.eye).norm();
  if (!(dist > 0.0)) fail("a target different from the eye", "both at the same point");
  const double un = c.up.norm();
  if (!(un > 0.0) || (c.target - c.eye).cross(c.up).norm() <= 1e-9 * dist * un)
    fail("an up vector not parallel to target - eye",
         "up = (" + format_number(c.up.x()) + ", " + format_number(c.up.y()) + ", " + format_number(c.up.z()) + ")");
  if (!(c.vertical_fov_deg > 0.0 && c.vertical_fov_deg < 180.0))
    fail("a vertical field of view in (0, 180) degrees", format_number(c.vertical_fov_deg));
  if (!(positive_finite(c.near) && positive_finite(c.far) && c.far > c.near))
    fail("0 < near < far (finite)", "near " + format_number(c.near) + ", far " + format_number(c.far));
}

}  // namespace

struct OffscreenRenderer::Impl {
  int width = 0, height = 0;
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // OSMesa's RGBA colour buffer, bottom row first
  GLuint floor_texture = 0;
  // Display lists of the unit meshes, compiled at first use (Mesa keeps their vertices: a frame uploads none);
  // 0 until then.
  GLuint box_list = 0;
  std::array<GLuint, kSides.size()> sphere_lists{}, cylinder_lists{};
  std::vector<std::uint8_t> readback;

  static void compile(GLuint& list, const UnitMesh& mesh) {
    if (list != 0) return;
    const GLuint id = glGenLists(1);
    if (id == 0) throw std::runtime_error("OffscreenRenderer: OpenGL cannot allocate a display list");
    glNewList(id, GL_COMPILE);
    glBegin(GL_TRIANGLES);
    for (std::size_t t = 0; t < mesh.normals.size(); ++t) {
      glNormal3dv(mesh.normals[t].data());
      for (std::size_t k = 0; k < 3; ++k) glVertex3dv(mesh.vertices[3 * t + k].data());
    }
    glEnd();
    glEndList();
    list = id;
  }

  ~Impl() {
    if (!ctx) return;
    if (OSMesaGetCurrentContext() == ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx);
  }

  void make_current() {
    if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OffscreenRenderer: OSMesa cannot make its context current for a " +
                               std::to_string(width) + " x " + std::to_string(height) + " buffer");
  }

  // State that stays for the context's lifetime.
  void init_state() {
    glDisable(GL_DITHER);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glShadeModel(GL_FLAT);
    glDisable(GL_CULL_FACE);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glHint(GL_PERSPECTIVE_CORRECTION_HINT, GL_NICEST);

    const GLfloat ambient[4] = {0.3f, 0.3f, 0.3f, 1.0f}, black[4] = {0, 0, 0, 1};
    const GLfloat key[4] = {0.6f, 0.6f, 0.6f, 1.0f}, fill[4] = {0.25f, 0.25f, 0.25f, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
    for (const auto& [light, diffuse] : {std::pair{GL_LIGHT0, key}, std::pair{GL_LIGHT1, fill}}) {
      glLightfv(light, GL_AMBIENT, black);
      glLightfv(light, GL_DIFFUSE, diffuse);
      glLightfv(light, GL_SPECULAR, black);
      glEnable(light);
    }
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, black);
    glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, black);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    glEnable(GL_COLOR_MATERIAL);
    glEnable(GL_NORMALIZE);  // the shapes' scaling reaches the normals (OpenGL applies the inverse transpose)

    // The checkerboard, 2 × 2 tiles, with its mipmaps down to 1 × 1 (box filter: exact, the levels down to 2 × 2
    // are checkerboards again, the last one the mean grey).
    glGenTextures(1, &floor_texture);
    glBindTexture(GL_TEXTURE_2D, floor_texture);
    std::vector<std::uint8_t> level(kFloorTexels * kFloorTexels * 3);
    for (int r = 0; r < kFloorTexels; ++r)
      for (int c = 0; c < kFloorTexels; ++c) {
        const bool light = (r < kFloorTexels / 2) == (c < kFloorTexels / 2);
        std::fill_n(level.begin() + 3 * (r * kFloorTexels + c), 3, light ? kLightTile : kDarkTile);
      }
    for (int n = kFloorTexels, lod = 0;; n /= 2, ++lod) {
      glTexImage2D(GL_TEXTURE_2D, lod, GL_RGB, n, n, 0, GL_RGB, GL_UNSIGNED_BYTE, level.data());
      if (n == 1) break;
      std::vector<std::uint8_t> next((n / 2) * (n / 2) * 3);
      for (int r = 0; r < n / 2; ++r)
        for (int c = 0; c < n / 2; ++c)
          for (int k = 0; k < 3; ++k) {
            const auto at = [&](int rr, int cc) { return int{level[3 * (rr * n + cc) + k]}; };
            next[3 * (r * (n / 2) + c) + k] = static_cast<std::uint8_t>(
                (at(2 * r, 2 * c) + at(2 * r, 2 * c + 1) + at(2 * r + 1, 2 * c) + at(2 * r + 1, 2 * c + 1) + 2) / 4);
          }
      level = std::move(next);
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
  }

  void draw_floor(const RenderScene& scene, const RenderCamera& camera) {
    // One quad reaching the far distance around the camera; texture coordinates in units of 2 tiles, so the
    // pattern is fixed to the world.
    const double h = camera.far, cx = camera.eye.x(), cy = camera.eye.y();
    glDisable(GL_LIGHTING);
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, floor_texture);
    glEnable(GL_POLYGON_OFFSET_FILL);  // behind lines and faces lying on the floor
    glPolygonOffset(1.0f, 1.0f);
    glBegin(GL_QUADS);
    const double xs[4] = {cx - h, cx + h, cx + h, cx - h}, ys[4] = {cy - h, cy - h, cy + h, cy + h};
    for (int k = 0; k < 4; ++k) {
      glTexCoord2d(xs[k] / (2.0 * kTile), ys[k] / (2.0 * kTile));
      glVertex3d(xs[k], ys[k], scene.floor_z);
    }
    glEnd();
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_TEXTURE_2D);
  }

  void draw_shapes(const RenderScene& scene, const RenderCamera& camera) {
    if (scene.shapes.empty()) return;
    // Focal length in pixels, for the shapes' size on screen.
    const double focal = 0.5 * height / std::tan(0.5 * camera.vertical_fov_deg * std::numbers::pi / 180.0);
    glEnable(GL_LIGHTING);
    for (std::size_t index = 0; index < scene.shapes.size(); ++index) {
      const RenderShape& s = scene.shapes[index];
      const Eigen::Vector3d scale = mesh_scale(s, index);  // checked by render()
      Eigen::Matrix4d model = Eigen::Matrix4d::Identity();
      model.topLeftCorner<3, 3>() = s.pose.linear() * scale.asDiagonal();
      model.topRightCorner<3, 1>() = s.pose.translation();
      const UnitMeshes& meshes = unit_meshes();
      GLuint* list = &box_list;
      const UnitMesh* mesh = &meshes.box;
      if (s.kind != RenderShape::Kind::box) {
        // Radius on screen, overestimated: as if the nearest point of the bounding sphere were on the view axis.
        const double stretch = s.pose.linear().colwise().norm().maxCoeff();
        const double radius = stretch * s.size.x();
        const bool sphere = s.kind == RenderShape::Kind::sphere;
        const double bound = sphere ? radius : stretch * std::hypot(s.size.x(), 0.5 * s.size.z());
        const double distance = std::max((camera.eye - s.pose.translation()).norm() - bound, camera.near);
        const std::size_t level = pick_level(sphere ? meshes.spheres : meshes.cylinders, focal * radius / distance);
        list = sphere ? &sphere_lists[level] : &cylinder_lists[level];
        mesh = sphere ? &meshes.spheres[level] : &meshes.cylinders[level];
      }
      compile(*list, *mesh);
      glPushMatrix();
      glMultMatrixd(model.data());
      glColor3f(s.color.x(), s.color.y(), s.color.z());
      glCallList(*list);
      glPopMatrix();
    }
    glDisable(GL_LIGHTING);
  }

  void draw_polylines(const RenderScene& scene) {
    glDisable(GL_LIGHTING);
    glColor3f(scene.polyline_color.x(), scene.polyline_color.y(), scene.polyline_color.z());
    glLineWidth(scene.polyline_width);
    glEnableClientState(GL_VERTEX_ARRAY);
    for (const std::vector<Eigen::Vector3d>& pl : scene.polylines) {
      if (pl.size() < 2) continue;
      static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));  // no padding: the points as they are
      glVertexPointer(3, GL_DOUBLE, static_cast<GLsizei>(sizeof(Eigen::Vector3d)), pl.data());
      glDrawArrays(GL_LINE_STRIP, 0, static_cast<GLsizei>(pl.size()));
    }
    glDisableClientState(GL_VERTEX_ARRAY);
  }
};

OffscreenRenderer::OffscreenRenderer(int width, int height) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("OffscreenRenderer: expected a positive width and height, got " +
                                std::to_string(width) + " x " + std::to_string(height));
  impl_ = std::make_unique<Impl>();
  impl_->width = width;
  impl_->height = height;
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!impl_->ctx)
    throw std::runtime_error("OffscreenRenderer: OSMesa cannot create an RGBA context with a 24-bit depth buffer");
  GLint max_w = 0, max_h = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
  if (max_w > 0 && max_h > 0 && (width > max_w || height > max_h))
    throw std::runtime_error("OffscreenRenderer: OSMesa cannot render " + std::to_string(width) + " x " +
                             std::to_string(height) + " pixels (its maximum is " + std::to_string(max_w) + " x " +
                             std::to_string(max_h) + ")");
  impl_->buffer.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4u);
  impl_->make_current();
  impl_->init_state();
}

OffscreenRenderer::~OffscreenRenderer() = default;

int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }

Image OffscreenRenderer::render(const RenderScene& scene, const RenderCamera& camera) {
  check_camera(camera);
  if (!(scene.polyline_width > 0.0f) || !std::isfinite(scene.polyline_width))
    throw std::invalid_argument("render: expected a positive finite polyline width, got " +
                                format_number(scene.polyline_width));
  for (std::size_t index = 0; index < scene.shapes.size(); ++index) {  // everything checked before drawing
    (void)mesh_scale(scene.shapes[index], index);
    if (!scene.shapes[index].pose.matrix().allFinite())
      throw std::invalid_argument("render: shape " + std::to_string(index) +
                                  ": expected a finite pose, got a non-finite component");
  }
  Impl& m = *impl_;
  m.make_current();
  const int w = m.width, h = m.height;
  glViewport(0, 0, w, h);
  glClearColor(scene.background.x(), scene.background.y(), scene.background.z(), 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  const Eigen::Matrix4d projection =
      perspective(camera.vertical_fov_deg, double(w) / double(h), camera.near, camera.far);
  const Eigen::Matrix4d view = look_at(camera);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(projection.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();  // light directions in eye coordinates (x right, y up, z towards the viewer)
  const GLfloat key_dir[4] = {-0.4f, 0.6f, 1.0f, 0.0f}, fill_dir[4] = {0.8f, -0.1f, 0.5f, 0.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, key_dir);
  glLightfv(GL_LIGHT1, GL_POSITION, fill_dir);
  glLoadMatrixd(view.data());

  if (scene.floor) m.draw_floor(scene, camera);
  m.draw_shapes(scene, camera);
  m.draw_polylines(scene);

  const std::size_t row = static_cast<std::size_t>(w) * 3u;
  m.readback.resize(row * static_cast<std::size_t>(h));
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, m.readback.data());
  if (const GLenum err = glGetError(); err != GL_NO_ERROR)
    throw std::runtime_error("render: OpenGL error " + std::to_string(err));

  Image out;
  out.width = w;
  out.height = h;
  out.rgb.resize(m.readback.size());
  for (int y = 0; y < h; ++y)  // OpenGL's rows start at the bottom
    std::memcpy(out.rgb.data() + static_cast<std::size_t>(y) * row,
                m.readback.data() + static_cast<std::size_t>(h - 1 - y) * row, row);
  return out;
}

void write_png(const Image& image, const std::filesystem::path& file) {
  check_image(image, "write_png");
  if (image.width == 0 || image.height == 0)
    throw std::invalid_argument("write_png: expected a non-empty image, got " + std::to_string(image.width) +
                                " x " + std::to_string(image.height));
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  // Row stride 0: width · 3, top row first. libpng removes a partly written file itself.
  if (!png_image_write_to_file(&png, file.c_str(), 0, image.rgb.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("write_png: cannot write '" + file.string() + "': " + why);
  }
}

Image read_png(const std::filesystem::path& file) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, file.c_str())) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("read_png: cannot read '" + file.string() + "': " + why);
  }
  png.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<int>(png.width);
  out.height = static_cast<int>(png.height);
  out.rgb.resize(std::size_t{png.width} * std::size_t{png.height} * 3u);  // libpng refuses sizes beyond 4 GB
  const png_color white{255, 255, 255};
  if (!png_image_finish_read(&png, &white, out.rgb.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("read_png: cannot read '" + file.string() + "': " + why);
  }
  return out;
}

Image hstack(const std::vector<Image>& images, int gap_px, Eigen::Vector3f gap_color) {
  if (gap_px < 0) throw std::invalid_argument("hstack: expected gap_px >= 0, got " + std::to_string(gap_px));
  Image out;
  if (images.empty()) return out;
  long long width = 0;
  for (const Image& im : images) {
    check_image(im, "hstack");
    width += im.width;
    out.height = std::max(out.height, im.height);
  }
  width += static_cast<long long>(gap_px) * static_cast<long long>(images.size() - 1);
  if (width > std::numeric_limits<int>::max())
    throw std::invalid_argument("hstack: expected a total width that fits an int, got " + std::to_string(width));
  out.width = static_cast<int>(width);
  const std::array<std::uint8_t, 3> fill{to_byte(gap_color.x()), to_byte(gap_color.y()), to_byte(gap_color.z())};
  out.rgb.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3u);
  for (std::size_t i = 0; i < out.rgb.size(); i += 3) std::copy(fill.begin(), fill.end(), out.rgb.begin() + i);
  std::size_t x0 = 0;  // first column of the current image
  const std::size_t out_row = static_cast<std::size_t>(out.width) * 3u;
  for (const Image& im : images) {
    const std::size_t row = static_cast<std::size_t>(im.width) * 3u;
    for (int y = 0; y < im.height; ++y)
      std::copy_n(im.rgb.begin() + static_cast<std::ptrdiff_t>(y * row), row,
                  out.rgb.begin() + static_cast<std::ptrdiff_t>(y * out_row + 3u * x0));
    x0 += static_cast<std::size_t>(im.width) + static_cast<std::size_t>(gap_px);
  }
  return out;
}

namespace {

// The first executable regular file named `ffmpeg` in a PATH directory (an empty entry is the working directory,
// as for execvp); empty if none or PATH is unset.
std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::string_view rest = path;
  while (true) {
    const std::size_t colon = rest.find(':');
    std::string dir(rest.substr(0, colon));
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/ffmpeg";
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    if (colon == std::string_view::npos) return {};
    rest.remove_prefix(colon + 1);
  }
}

}  // namespace

bool encode_mp4(const std::string& frame_pattern, double fps, const std::filesystem::path& out) {
  if (!positive_finite(fps))
    throw std::invalid_argument("encode_mp4: expected a positive finite fps, got " + format_number(fps));
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty()) return false;

  // An output name starting with '-' would read as an option.
  const std::string out_arg = out.is_relative() && out.string().starts_with('-') ? "./" + out.string() : out.string();
  std::vector<std::string> args = {ffmpeg, "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                                   "-framerate", c_locale_number(fps), "-i", frame_pattern,
                                   "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p",
                                   "-f", "mp4", out_arg};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  const std::string what = "encode_mp4: ffmpeg encoding '" + frame_pattern + "' into '" + out.string() + "'";
  int pipe_fd[2];
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0)
    throw std::runtime_error(what + ": cannot create a pipe: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 2);  // stderr into the pipe (dup2 clears O_CLOEXEC)
  pid_t pid = 0;
  const int spawn_rc = ::posix_spawn(&pid, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fd[1]);
  if (spawn_rc != 0) {
    ::close(pipe_fd[0]);
    throw std::runtime_error(what + ": cannot start " + ffmpeg + ": " + std::strerror(spawn_rc));
  }
  std::string errors;  // ffmpeg's stderr, read to its end so that ffmpeg never blocks on a full pipe
  char chunk[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fd[0], chunk, sizeof chunk);
    if (n > 0) errors.append(chunk, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR) break;
  }
  ::close(pipe_fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(what + ": waitpid failed: " + std::strerror(errno));
  constexpr std::size_t kKeep = 2000;  // the end of a long error output is the informative part
  if (errors.size() > kKeep) errors = "…" + errors.substr(errors.size() - kKeep);
  while (!errors.empty() && (errors.back() == '\n' || errors.back() == '\r')) errors.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                              : "signal " + std::to_string(WTERMSIG(status));
    throw std::runtime_error(what + " failed (" + how + ")" + (errors.empty() ? "" : ": " + errors));
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(out, ec) || std::filesystem::file_size(out, ec) == 0)
    throw std::runtime_error(what + ": ffmpeg succeeded but wrote no file" + (errors.empty() ? "" : ": " + errors));
  return true;
}

}  // namespace walkrun
