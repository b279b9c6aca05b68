#include "walkrun/sim/robot_model.h"

#include <algorithm>

#include "walkrun/core/scenario.h"
#include "walkrun/core/format.h"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace walkrun {

double RobotModel::total_mass() const {
  double m = 0.0;
  for (const RobotLink& l : links) m += l.mass;
  return m;
}

int RobotModel::actuated_joints() const {
  int n = 0;
  for (const RobotJoint& j : joints) n += j.type == RobotJoint::Type::revolute;
  return n;
}

std::vector<const RobotJoint*> RobotModel::actuated() const {
  std::vector<const RobotJoint*> a;
  for (const RobotJoint& j : joints)
    if (j.type == RobotJoint::Type::revolute) a.push_back(&j);
  return a;
}

RobotModel with_scaled_masses(const RobotModel& model, double factor) {
  if (!(std::isfinite(factor) && factor > 0.0))
    throw std::invalid_argument("with_scaled_masses: expected a finite factor > 0, got " + format_number(factor));
  RobotModel scaled = model;
  for (RobotLink& l : scaled.links) {
    l.mass *= factor;
    l.inertia *= factor;
  }
  return scaled;
}

const RobotLink& RobotModel::link(const std::string& n) const {
  for (const RobotLink& l : links)
    if (l.name == n) return l;
  throw std::invalid_argument("robot model: expected a link named " + n + ", got none");
}

std::vector<const RobotJoint*> joint_chain(const RobotModel& model, const std::string& link) {
  std::vector<const RobotJoint*> chain;
  for (std::string at = link; at != model.root;) {
    const auto it = std::find_if(model.joints.begin(), model.joints.end(), [&](const RobotJoint& j) { return j.child == at; });
    if (it == model.joints.end()) throw std::invalid_argument("robot model: expected link " + at + " in the tree, got none");
    chain.push_back(&*it);
    at = it->parent;
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

std::optional<Eigen::Vector3d> sole_center(const RobotLink& foot) {
  if (!foot.box) return std::nullopt;
  return foot.box->first - Eigen::Vector3d(0, 0, 0.5 * foot.box->second.z());
}

namespace {

Eigen::Vector3d vec(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

bool has_rotation(const urdf::Pose& p) {
  double r = 0, pi = 0, y = 0;
  p.rotation.getRPY(r, pi, y);
  return std::abs(r) > 1e-12 || std::abs(pi) > 1e-12 || std::abs(y) > 1e-12;
}

/// "a, b, c" of the model's link names (or of its revolute joints), for an error message.
std::string link_list(const RobotModel& m, bool joints = false) {
  std::string out;
  if (joints) {
    for (const RobotJoint* j : m.actuated()) out += (out.empty() ? "" : ", ") + j->name;
  } else {
    for (const RobotLink& l : m.links) out += (out.empty() ? "" : ", ") + l.name;
  }
  return out.empty() ? "none" : out;
}

/// Throws unless the model has a link named `n`, naming its `role` and the model's links.
void require_link(const RobotModel& m, const char* role, const std::string& n) {
  if (std::none_of(m.links.begin(), m.links.end(), [&](const RobotLink& l) { return l.name == n; }))
    throw std::invalid_argument(std::string("robot model: expected a link named ") + n + " (" + role +
                                "), got none among " + link_list(m));
}

}  // namespace

void check_link_names(const RobotModel& m, const RobotLinkNames& names) {
  require_link(m, "left_foot", names.left_foot);
  require_link(m, "right_foot", names.right_foot);
  require_link(m, "torso", names.torso);
  for (const std::string& n : names.near_ground) require_link(m, "near_ground", n);
  if (names.hands.size() != names.shoulders.size())
    throw std::invalid_argument("robot model: expected as many shoulders as hands, got " +
                                std::to_string(names.shoulders.size()) + " and " + std::to_string(names.hands.size()));
  for (const std::string& n : names.hands) require_link(m, "hands", n);
  for (const std::string& n : names.shoulders) require_link(m, "shoulders", n);
  const std::vector<const RobotJoint*> act = m.actuated();
  for (const std::string& n : names.knees)
    if (std::none_of(act.begin(), act.end(), [&](const RobotJoint* j) { return j->name == n; }))
      throw std::invalid_argument("robot model: expected a revolute joint named " + n + " (knees), got none among " +
                                  link_list(m, true));
}

namespace {
/// Offset of the first byte that does not start or continue a well-formed UTF-8 sequence (RFC 3629: no overlong
/// forms, no surrogates, ≤ U+10FFFF), or npos.
std::size_t first_invalid_utf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = p[i];
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c < 0x80) len = 1;
    else if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) len = 3, lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    else if (c >= 0xF0 && c <= 0xF4) len = 4, lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    else return i;
    if (i + len > n) return i;  // a sequence cut off by the end of the text
    for (std::size_t k = 1; k < len; ++k) {
      const unsigned char b = p[i + k];
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return i;
    }
    i += len;
  }
  return std::string::npos;
}
}  // namespace

RobotModel parse_robot_model(const std::string& xml, const RobotLinkNames& names) {
  // Debian's TinyXML 2.6.2 (urdfdom's parser) reads past the end of a text that ends inside a UTF-8 sequence (20
  // heap over-reads found by tests/fuzz/urdf_fuzz.cpp, tests/fuzz/regressions/urdf): such text never reaches it.
  if (const std::size_t bad = first_invalid_utf8(xml); bad != std::string::npos)
    throw std::invalid_argument("robot model: expected UTF-8 text, got an invalid or truncated sequence at byte " +
                                std::to_string(bad));
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(xml);
  if (!u) throw std::invalid_argument("robot model: expected valid URDF, got text urdfdom cannot parse");
  RobotModel m;
  m.name = u->getName();
  const urdf::LinkConstSharedPtr root = u->getRoot();
  if (!root) throw std::invalid_argument("robot model: expected a root link, got none");
  m.root = root->name;
  std::function<void(const urdf::LinkConstSharedPtr&)> visit = [&](const urdf::LinkConstSharedPtr& l) {
    RobotLink link;
    link.name = l->name;
    if (!l->inertial || !(l->inertial->mass > 0.0))
      throw std::invalid_argument("robot model: link " + l->name + ": expected a positive mass, got " +
                                  (l->inertial ? std::to_string(l->inertial->mass) : std::string("none")));
    const urdf::Inertial& in = *l->inertial;
    if (has_rotation(in.origin))
      throw std::invalid_argument("robot model: link " + l->name + ": expected an inertial origin without rotation");
    link.mass = in.mass;
    link.com = vec(in.origin.position);
    link.inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    auto take_box = [&](const urdf::GeometrySharedPtr& g, const urdf::Pose& origin) {
      if (link.box || !g || g->type != urdf::Geometry::BOX || has_rotation(origin)) return;
      const auto& b = static_cast<const urdf::Box&>(*g);
      link.box = std::make_pair(vec(origin.position), vec(b.dim));
    };
    for (const urdf::CollisionSharedPtr& c : l->collision_array) take_box(c->geometry, c->origin);
    if (l->collision && l->collision_array.empty()) take_box(l->collision->geometry, l->collision->origin);
    for (const urdf::VisualSharedPtr& v : l->visual_array) take_box(v->geometry, v->origin);
    if (l->visual && l->visual_array.empty()) take_box(l->visual->geometry, l->visual->origin);
    m.links.push_back(link);
    for (const urdf::JointSharedPtr& j : l->child_joints) {
      RobotJoint joint;
      joint.name = j->name;
      joint.parent = j->parent_link_name;
      joint.child = j->child_link_name;
      if (has_rotation(j->parent_to_joint_origin_transform))
        throw std::invalid_argument("robot model: joint " + j->name + ": expected an origin without rotation");
      joint.origin = vec(j->parent_to_joint_origin_transform.position);
      if (j->type == urdf::Joint::REVOLUTE) {
        joint.type = RobotJoint::Type::revolute;
        joint.axis = vec(j->axis);
        if (!(std::abs(joint.axis.norm() - 1.0) < 1e-9))
          throw std::invalid_argument("robot model: joint " + j->name + ": expected a unit axis");
        if (!j->limits || !(j->limits->lower < j->limits->upper) || !(j->limits->effort > 0.0))
          throw std::invalid_argument("robot model: joint " + j->name +
                                      ": expected limits with lower < upper and a positive effort");
        joint.lower = j->limits->lower;
        joint.upper = j->limits->upper;
        joint.effort = j->limits->effort;
        joint.velocity = j->limits->velocity;
      } else if (j->type == urdf::Joint::FIXED) {
        joint.type = RobotJoint::Type::fixed;
      } else {
        throw std::invalid_argument("robot model: joint " + j->name + ": expected type revolute or fixed");
      }
      m.joints.push_back(joint);
      visit(u->getLink(j->child_link_name));
    }
  };
  visit(root);
  require_link(m, "left_foot", names.left_foot);  // a humanoid with two feet
  require_link(m, "right_foot", names.right_foot);
  return m;
}

RobotModel load_robot_model(const std::filesystem::path& file, const RobotLinkNames& names) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open the URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_robot_model(ss.str(), names);
}

namespace {
std::string v17(const Eigen::Vector3d& v) { return format_number(v.x()) + " " + format_number(v.y()) + " " + format_number(v.z()); }
}  // namespace

std::string robot_model_urdf(const RobotModel& m) {
  std::string s = "<?xml version=\"1.0\"?>\n<robot name=\"" + m.name + "\">\n";
  for (const RobotLink& l : m.links) {
    const Eigen::Matrix3d& I = l.inertia;
    s += "  <link name=\"" + l.name + "\"><inertial><origin xyz=\"" + v17(l.com) + "\" rpy=\"0 0 0\"/><mass value=\"" +
         format_number(l.mass) + "\"/><inertia ixx=\"" + format_number(I(0, 0)) + "\" ixy=\"" + format_number(I(0, 1)) + "\" ixz=\"" + format_number(I(0, 2)) +
         "\" iyy=\"" + format_number(I(1, 1)) + "\" iyz=\"" + format_number(I(1, 2)) + "\" izz=\"" + format_number(I(2, 2)) + "\"/></inertial>";
    if (l.box)
      s += "<collision><origin xyz=\"" + v17(l.box->first) + "\" rpy=\"0 0 0\"/><geometry><box size=\"" +
           v17(l.box->second) + "\"/></geometry></collision>";
    s += "</link>\n";
  }
  for (const RobotJoint& j : m.joints) {
    const bool rev = j.type == RobotJoint::Type::revolute;
    s += "  <joint name=\"" + j.name + "\" type=\"" + (rev ? "revolute" : "fixed") + "\"><parent link=\"" + j.parent +
         "\"/><child link=\"" + j.child + "\"/><origin xyz=\"" + v17(j.origin) + "\" rpy=\"0 0 0\"/>";
    if (rev)
      s += "<axis xyz=\"" + v17(j.axis) + "\"/><limit lower=\"" + format_number(j.lower) + "\" upper=\"" + format_number(j.upper) +
           "\" effort=\"" + format_number(j.effort) + "\" velocity=\"" + format_number(j.velocity) + "\"/>";
    s += "</joint>\n";
  }
  return s + "</robot>\n";
}

std::filesystem::path shipped_model_dir() {
  // Installed: <prefix>/bin/walkrun finds <prefix>/share/walkrun/models (wherever the prefix was moved to).
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = (exe.parent_path() / WALKRUN_SIM_MODELS_FROM_BINDIR).lexically_normal();
    if (std::filesystem::is_regular_file(installed / "toro.urdf", ec)) return installed;
  }
  return WALKRUN_SIM_MODEL_DIR;  // the build tree's programs: the source tree
}

std::filesystem::path toro_urdf_path() { return shipped_model_dir() / "toro.urdf"; }

}  // namespace walkrun
