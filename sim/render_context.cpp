// The offscreen renderer (OffscreenRenderer): an OSMesa RGBA context with its lights, floor texture and display
// lists of the unit meshes (render_mesh.cpp), the camera's projection, and a frame drawn and read back.
#include "walkrun/sim/render.h"

#include "walkrun/core/scenario.h"  // format_number

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "render_internal.h"
#include "walkrun/core/format.h"

namespace walkrun {

using namespace render_internal;  // the unit meshes (render_internal.h)

namespace {

constexpr double kTile = 0.25;    // floor tile edge (m)
constexpr int kFloorTexels = 64;  // floor texture: 2 × 2 tiles of 32 × 32 texels, repeated
constexpr std::uint8_t kLightTile = 200, kDarkTile = 150;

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

}  // namespace walkrun
