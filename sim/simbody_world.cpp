// The simulated world (simbody_world.h). C++17: Simbody 3.7's headers do not compile as C++20.
#include "simbody_world.h"

#include <chrono>
#include <optional>
#include <cmath>
#include <stdexcept>

#include "simbody_build.h"

namespace walkrun::detail {

namespace {

Eigen::Vector3d e3(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }

Eigen::Isometry3d iso(const SimTK::Transform& X) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = X.R()[r][c];
  T.translation() = e3(X.p());
  return T;
}

}  // namespace

/// Sole-corner contact with the tops of the stepping stones (Simbody 3.7 has no sphere–brick contact), with the
/// law Simbody's compliant contact applies to the floor (HuntCrossleyForce.h), for two equal materials (sphere and
/// stone): s₁ = E^{2/3}/(E^{2/3} + E^{2/3}) = ½, so E_eff = (s₁ E^{2/3})^{3/2} = E/(2√2), c_eff = c, μ_eff = μ; a
/// sphere of radius R on a plane: k = 4/3 √R E_eff and f_n = k δ^{3/2} (1 + 3/2 c δ̇) at penetration δ; Hollars'
/// friction f_t = −f_n μ(v) v̂ with μ(v) = min(v/v_t, 1)(μ_d + 2(μ_s − μ_d)/(1 + (v/v_t)²)) + μ_v v for the slip
/// speed v. Only the tops act (the swing clears the sides by the swing height). `tests/simulation_test.cpp`
/// checks that soles sink into a stone exactly as far as into the floor.
struct StoneContact {
  const std::vector<GroundBox>* stones = nullptr;
  ContactParameters p;
  double floor_z = 0.0;
  /// Whether this force element also carries the floor (the anchor friction: no compliant contact subsystem).
  bool floor = false;
  /// Top height of the stone under (x, y), or NaN.
  double top_at(double x, double y) const {
    double z = std::nan("");
    for (const GroundBox& b : *stones) {
      // (x, y) in the box's frame: rotated by −yaw about its centre.
      const double c = std::cos(b.yaw), s = std::sin(b.yaw), dx = x - b.center.x(), dy = y - b.center.y();
      const double u = c * dx + s * dy, w = -s * dx + c * dy;
      if (std::abs(u) <= b.half_extents.x() && std::abs(w) <= b.half_extents.y()) {
        const double top = b.center.z() + b.half_extents.z();
        if (!(z >= top)) z = top;
      }
    }
    return z;
  }
  /// Penetration δ (m) of a corner sphere whose lowest point is at `low`: into a stone's top layer (5 cm), else into
  /// the floor when this element carries it; 0 when not touching.
  double depth(const Eigen::Vector3d& low) const {
    const double top = stones->empty() ? std::nan("") : top_at(low.x(), low.y());
    if (!std::isnan(top) && top - low.z() > 0.0 && top - low.z() <= 0.05) return top - low.z();
    if (floor && floor_z - low.z() > 0.0) return floor_z - low.z();
    return 0.0;
  }
  /// Hertz–Hunt–Crossley normal force (N) at penetration δ > 0 and world velocity v of the contact point.
  double normal(double delta, const Eigen::Vector3d& v) const {
    const double k = 4.0 / 3.0 * std::sqrt(p.sphere_radius) * p.stiffness / (2.0 * std::sqrt(2.0));
    return std::max(0.0, k * delta * std::sqrt(delta) * (1.0 - 1.5 * p.dissipation * v.z()));  // δ̇ = −v_z
  }
  /// Force on a corner sphere whose lowest point is at `low` moving with `v` (world), zero when not in contact; with
  /// the anchor friction, `anchor` is the corner's anchor in the ground plane (none before the first tick in contact).
  Eigen::Vector3d force(const Eigen::Vector3d& low, const Eigen::Vector3d& v, const Eigen::Vector2d* anchor) const {
    const double delta = depth(low);
    if (delta <= 0.0) return Eigen::Vector3d::Zero();
    const double fn = normal(delta, v);
    Eigen::Vector3d f(0, 0, fn);
    const Eigen::Vector2d vt = v.head<2>();
    if (p.friction == ContactParameters::Friction::anchor) {
      // f_t = −k_t (p − a) − c_t v, within the static cone |f_t| ≤ μ_s f_n (clipped: continuous in the state).
      Eigen::Vector2d ft = -p.anchor_damping * vt;
      if (anchor != nullptr) ft -= p.anchor_stiffness * (low.head<2>() - *anchor);
      const double bound = p.static_friction * fn, norm = ft.norm();
      if (norm > bound) ft *= bound / norm;
      f.head<2>() = ft;
      return f;
    }
    const double speed = vt.norm();
    if (speed > 0.0) {
      const double r = speed / p.transition_velocity;
      const double mu = std::min(r, 1.0) * (p.dynamic_friction + 2.0 * (p.static_friction - p.dynamic_friction) /
                                                                      (1.0 + r * r)) +
                        p.viscous_friction * speed;
      f.head<2>() = -mu * fn * vt / speed;
    }
    return f;
  }
};

/// The stone contact as a Simbody force element.
class StoneForce : public SimTK::Force::Custom::Implementation {
 public:
  explicit StoneForce(const SimbodyWorld::Impl& world) : world_(world) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector&) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimbodyWorld::Impl& world_;
};

/// Calls the controller every period and writes its torques into Force::DiscreteForces (held until the next tick).
class ControlHandler : public SimTK::PeriodicEventHandler {
 public:
  ControlHandler(SimbodyWorld::Impl& world, double period) : SimTK::PeriodicEventHandler(period), world_(world) {}
  void handleEvent(SimTK::State& state, SimTK::Real, bool& shouldTerminate) const override;
  /// Runs the controller on `state` and stores its torques; false when it asks to stop.
  static bool apply(SimbodyWorld::Impl& w, SimTK::State& state);

 private:
  SimbodyWorld::Impl& world_;
};

struct SimbodyWorld::Impl {
  WorldSetup setup;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  SimTK::Force::Gravity gravity{forces, matter, -SimTK::ZAxis, setup.gravity};
  SimTK::Force::DiscreteForces discrete{forces, matter};
  simbody::BuiltRobot robot;
  SimTK::MobilizedBodyIndex left, right, torso;
  std::vector<SimTK::MobilizedBodyIndex> hands, shoulders;  // ArmLinks::hands, ::shoulders
  std::vector<SimTK::MobilizedBodyIndex> links;  // RobotModel order
  std::vector<int> joint_q, joint_u;
  std::vector<SimTK::Force::MobilityLinearStop> stops;  ///< per revolute joint (RobotModel order), when enabled
  SimTK::State state;
  int nu = 0;
  ControlCallback control;
  IntegratorStats stats;
  bool control_threw = false;
  std::string integrator_failure;  ///< why the last run() stopped early, when the integrator failed
  StoneContact stone_contact;
  std::vector<Eigen::Vector3d> corner_stations;  // sphere centres in the foot frame
  /// The anchor friction's anchors, per corner sphere (left foot's, then right foot's; ground plane, m): where its
  /// contact began, dragged along when it slides; none while the corner is off the ground. Moved at the ticks only.
  std::vector<std::optional<Eigen::Vector2d>> anchors;
  /// The tree for the composite-rigid-body mass matrix and the frame Jacobians: per mobilized body (Simbody's
  /// index; 0 = Ground) its parent, first u and number of u's.
  struct TreeNode {
    int parent = -1, first_u = 0, num_u = 0;
  };
  std::vector<TreeNode> tree;
  /// Per-tick scratch, per mobilized body: the hinge-matrix columns H (in Ground, at the body origin) and the origin.
  mutable std::vector<std::array<SimTK::SpatialVec, 6>> hinge;
  mutable std::vector<SimTK::Vec3> origin;

  // The RobotModel is read here only, never copied: its implicit copy constructor, instantiated in this C++17 TU,
  // would differ from the C++20 TUs' (tests/odr_check.sh).
  Impl(const RobotModel& m, const WorldSetup& s, const ArmLinks& arms) : setup(s) {
    const ContactParameters& c = setup.contact;
    const SimTK::ContactMaterial material(c.stiffness, c.dissipation, c.static_friction, c.dynamic_friction,
                                          c.viscous_friction);
    contact.setTransitionVelocity(c.transition_velocity);
    const bool compliant = c.friction == ContactParameters::Friction::stribeck;  // else StoneForce carries the floor
    // A half-space fills x > 0 of its frame: R_y(π/2) maps that x onto world −z, so the floor is z < floor_z.
    if (compliant)
      matter.Ground().updBody().addContactSurface(
          SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0, 0, s.floor_z)),
          SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), material));
    // Corner spheres on both soles, their lowest points on the sole plane; one clique so feet never collide.
    const SimTK::ContactCliqueId clique = SimTK::ContactSurface::createNewContactClique();
    for (const Eigen::Vector3d& corner : s.corners)
      corner_stations.push_back(s.sole_center + corner + Eigen::Vector3d(0, 0, c.sphere_radius));
    robot = simbody::build_robot(m, matter, [&](const RobotLink& l, SimTK::Body::Rigid& body) {
      if (!compliant || (l.name != s.left_foot && l.name != s.right_foot)) return;
      for (const Eigen::Vector3d& p : corner_stations) {
        SimTK::ContactSurface surface(SimTK::ContactGeometry::Sphere(c.sphere_radius), material);
        surface.joinClique(clique);
        body.addContactSurface(SimTK::Transform(simbody::v3(p)), surface);
      }
    });
    left = robot.bodies.at(s.left_foot);
    right = robot.bodies.at(s.right_foot);
    const auto t = robot.bodies.find(s.torso);
    if (t == robot.bodies.end())
      // Messages are built with append(), a member libstdc++ instantiates itself: a std::string operator+ here
      // would emit an inline copy under -std=c++17 whose code differs from the C++20 TUs' (tests/odr_check.sh).
      throw std::invalid_argument(std::string("simulate: expected a torso link named ").append(s.torso).append(", got none"));
    torso = t->second;
    if (arms.hands.size() != arms.shoulders.size())
      throw std::invalid_argument("simulate: expected as many shoulders as hands");
    for (const auto& [names, bodies] : {std::pair{&arms.hands, &hands}, std::pair{&arms.shoulders, &shoulders}})
      for (const std::string& n : *names) {
        const auto b = robot.bodies.find(n);
        if (b == robot.bodies.end())
          throw std::invalid_argument(std::string("simulate: expected an arm link named ").append(n).append(", got none"));
        bodies->push_back(b->second);
      }
    for (const RobotLink& l : m.links) links.push_back(robot.bodies.at(l.name));
    if (setup.joint_stops.enabled) {
      std::size_t k = 0;  // joint_bodies lists the revolute joints in model order
      for (const RobotJoint& j : m.joints) {
        if (j.type != RobotJoint::Type::revolute) continue;
        stops.emplace_back(forces, matter.getMobilizedBody(robot.joint_bodies[k++]), SimTK::MobilizerQIndex(0),
                           setup.joint_stops.stiffness, setup.joint_stops.dissipation, j.lower, j.upper);
      }
    }
    system.addEventHandler(new ControlHandler(*this, s.control_period));  // the system owns it
    stone_contact.stones = &setup.stones;
    stone_contact.p = c;
    stone_contact.floor_z = setup.floor_z;
    stone_contact.floor = !compliant;
    anchors.assign(2 * corner_stations.size(), std::nullopt);
    if (!setup.stones.empty() || !compliant) SimTK::Force::Custom(forces, new StoneForce(*this));  // the subsystem owns it
    system.realizeTopology();
    state = system.getDefaultState();
    system.realizeModel(state);
    nu = state.getNU();
    for (SimTK::MobilizedBodyIndex b : robot.joint_bodies) {
      const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
      joint_q.push_back(mb.getFirstQIndex(state));
      joint_u.push_back(mb.getFirstUIndex(state));
    }
    // The controller's ν ordering is [base 6; joints in model order]: Simbody numbers u by mobilized body, which is
    // the model order, so the mapping is the identity — checked, since the controller depends on it.
    for (std::size_t j = 0; j < joint_u.size(); ++j)
      SimTK_ASSERT_ALWAYS(joint_u[j] == 6 + static_cast<int>(j), "walkrun: unexpected Simbody u ordering");
    tree.resize(static_cast<std::size_t>(matter.getNumBodies()));
    for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
      const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
      TreeNode& n = tree[b];
      n.parent = mb.getParentMobilizedBody().getMobilizedBodyIndex();
      n.first_u = mb.getFirstUIndex(state);
      n.num_u = mb.getNumU(state);
      SimTK_ASSERT_ALWAYS(n.num_u <= 6 && n.parent < static_cast<int>(b), "walkrun: unexpected Simbody tree");
    }
    hinge.resize(tree.size());
    origin.resize(tree.size());
    system.realize(state, SimTK::Stage::Position);
  }

  /// Reads every body's hinge-matrix columns and origin (state at Stage::Position).
  void read_hinges() const {
    for (SimTK::MobilizedBodyIndex b(1); b < static_cast<int>(tree.size()); ++b) {
      const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
      origin[b] = mb.getBodyOriginLocation(state);
      for (int k = 0; k < tree[b].num_u; ++k) hinge[b][static_cast<std::size_t>(k)] = mb.getHCol(state, SimTK::MobilizerUIndex(k));
    }
  }

  /// The mass matrix by the composite-rigid-body algorithm (Featherstone, Rigid Body Dynamics Algorithms, §6.2),
  /// in Simbody's spatial algebra (everything in Ground): body i's composite inertia Rᵢ (about its origin oᵢ) times
  /// its hinge column hᵢₖ is the spatial force Fᵢₖ = Rᵢ hᵢₖ = [moment about oᵢ; force] that a unit u̇ᵢₖ needs for the
  /// rigid subtree; its element against an ancestor-or-self j's column h_jl is the power pairing at o_j,
  ///   M(u_jl, u_ik) = h_jl,ω · (mᵢₖ + (oᵢ − o_j) × fᵢₖ) + h_jl,v · fᵢₖ,
  /// and zero between bodies on different branches. O(n · depth) against calcM's n O(n) passes; read_hinges() first.
  void mass_matrix(Eigen::MatrixXd& M) const {
    M.setZero(nu, nu);
    matter.realizeCompositeBodyInertias(state);
    for (std::size_t i = 1; i < tree.size(); ++i) {
      const SimTK::SpatialInertia& R = matter.getCompositeBodyInertia(state, SimTK::MobilizedBodyIndex(static_cast<int>(i)));
      for (int k = 0; k < tree[i].num_u; ++k) {
        const SimTK::SpatialVec F = R * hinge[i][static_cast<std::size_t>(k)];
        const int col = tree[i].first_u + k;
        for (int j = static_cast<int>(i); j > 0; j = tree[static_cast<std::size_t>(j)].parent) {
          const SimTK::Vec3 moment = F[0] + (origin[i] - origin[static_cast<std::size_t>(j)]) % F[1];
          for (int l = 0; l < tree[static_cast<std::size_t>(j)].num_u; ++l) {
            const SimTK::SpatialVec& h = hinge[static_cast<std::size_t>(j)][static_cast<std::size_t>(l)];
            const double m = ~h[0] * moment + ~h[1] * F[1];
            const int row = tree[static_cast<std::size_t>(j)].first_u + l;
            M(row, col) = m;
            M(col, row) = m;
          }
        }
      }
    }
  }

  /// The 6 × nu Jacobian of the frame on body b at the ground point p (rows ω, v in Ground): the chain's hinge columns
  /// shifted from each body's origin o_j to p, [h_ω; h_v + h_ω × (p − o_j)]; zero off the chain. read_hinges() first.
  void frame_jacobian(SimTK::MobilizedBodyIndex b, const SimTK::Vec3& p, Matrix6Xd& J) const {
    J.setZero(6, nu);
    for (int j = b; j > 0; j = tree[static_cast<std::size_t>(j)].parent)
      for (int l = 0; l < tree[static_cast<std::size_t>(j)].num_u; ++l) {
        const SimTK::SpatialVec& h = hinge[static_cast<std::size_t>(j)][static_cast<std::size_t>(l)];
        const SimTK::Vec3 v = h[1] + h[0] % (p - origin[static_cast<std::size_t>(j)]);
        const int c = tree[static_cast<std::size_t>(j)].first_u + l;
        for (int r = 0; r < 3; ++r) {
          J(r, c) = h[0][r];
          J(3 + r, c) = v[r];
        }
      }
  }

  FrameState frame(SimTK::MobilizedBodyIndex b, const Eigen::Vector3d& station, DynamicsRoute route) const {
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
    FrameState f;
    const SimTK::Transform X = mb.getBodyTransform(state);
    f.pose = iso(X);
    f.pose.translation() = e3(mb.findStationLocationInGround(state, simbody::v3(station)));
    const SimTK::Vec3 w = mb.getBodyAngularVelocity(state);
    const SimTK::Vec3 v = mb.findStationVelocityInGround(state, simbody::v3(station));
    f.velocity << e3(w), e3(v);
    if (route == DynamicsRoute::simbody_operators) {
      SimTK::Matrix J;
      matter.calcFrameJacobian(state, b, simbody::v3(station), J);
      f.jacobian.resize(6, nu);
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < nu; ++c) f.jacobian(r, c) = J(r, c);
    } else {
      frame_jacobian(b, mb.findStationLocationInGround(state, simbody::v3(station)), f.jacobian);
    }
    const SimTK::SpatialVec bias = matter.calcBiasForFrameJacobian(state, b, simbody::v3(station));
    f.bias_acceleration << e3(bias[0]), e3(bias[1]);
    return f;
  }

  RobotState read(DynamicsRoute route = DynamicsRoute::composite_rigid_body) const {
    system.realize(state, SimTK::Stage::Velocity);
    RobotState r;
    r.time = state.getTime();
    read_hinges();
    if (route == DynamicsRoute::simbody_operators) {
      SimTK::Matrix M;
      matter.calcM(state, M);  // n passes of the O(n) M·v operator
      r.mass_matrix.resize(nu, nu);
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nu; ++j) r.mass_matrix(i, j) = M(i, j);
    } else {
      mass_matrix(r.mass_matrix);
    }
    // h = C(q, ν) − g(q) (7.8): the residual of the equations of motion with ν̇ = 0 and gravity as the only applied
    // force — Force::Gravity's own body forces (m g at each mass centre, as spatial forces at the body origins).
    const SimTK::Vector_<SimTK::SpatialVec>& body_forces = gravity.getBodyForces(state);
    SimTK::Vector residual;
    matter.calcResidualForceIgnoringConstraints(state, SimTK::Vector(nu, 0.0), body_forces, SimTK::Vector(nu, 0.0),
                                                residual);
    r.bias.resize(nu);
    for (int i = 0; i < nu; ++i) r.bias(i) = residual[i];
    const int nj = static_cast<int>(joint_q.size());
    r.joint_positions.resize(nj);
    r.joint_velocities.resize(nj);
    for (int j = 0; j < nj; ++j) {
      r.joint_positions(j) = state.getQ()[joint_q[static_cast<std::size_t>(j)]];
      r.joint_velocities(j) = state.getU()[joint_u[static_cast<std::size_t>(j)]];
    }
    r.left_foot = frame(left, setup.sole_center, route);
    r.right_foot = frame(right, setup.sole_center, route);
    r.torso = frame(torso, Eigen::Vector3d::Zero(), route);
    for (SimTK::MobilizedBodyIndex b : hands) r.hands.push_back(frame(b, Eigen::Vector3d::Zero(), route));
    for (SimTK::MobilizedBodyIndex b : shoulders) r.shoulders.push_back(frame(b, Eigen::Vector3d::Zero(), route));
    r.com = e3(matter.calcSystemMassCenterLocationInGround(state));
    r.com_velocity = e3(matter.calcSystemMassCenterVelocityInGround(state));
    r.angular_momentum = e3(matter.calcSystemCentralMomentum(state)[0]);
    return r;
  }

  /// Calls f(foot body, point in the foot frame, force in the world) for each corner sphere pressing on a stone;
  /// `st` realized to Stage::Velocity.
  template <class F>
  void for_each_stone_force(const SimTK::State& st, F&& f) const {
    if (setup.stones.empty() && !stone_contact.floor) return;
    std::size_t i = 0;
    for (SimTK::MobilizedBodyIndex b : {left, right}) {
      const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
      for (const Eigen::Vector3d& station : corner_stations) {
        const std::optional<Eigen::Vector2d>& anchor = anchors[i++];
        const SimTK::Vec3 c = mb.findStationLocationInGround(st, simbody::v3(station));
        const SimTK::Vec3 v = mb.findStationVelocityInGround(st, simbody::v3(station));
        const Eigen::Vector3d low = e3(c) - Eigen::Vector3d(0, 0, setup.contact.sphere_radius);
        const Eigen::Vector3d force = stone_contact.force(low, e3(v), anchor ? &*anchor : nullptr);
        if (force.squaredNorm() == 0.0) continue;
        // applied at the sphere's lowest point, in the foot frame: station + R_GBᵀ (0, 0, −R)
        f(b, station + e3(~mb.getBodyRotation(st) * SimTK::Vec3(0, 0, -setup.contact.sphere_radius)), force);
      }
    }
  }

  /// The anchor friction's tick (state at Stage::Velocity): a corner off the ground loses its anchor, one touching
  /// without one anchors where it is, and one whose spring is stretched past the static cone, k_t |p − a| > μ_s f_n,
  /// slides: its anchor is dragged to μ_d f_n / k_t behind it, so that it pulls with the dynamic friction.
  void move_anchors(const SimTK::State& st) {
    if (stone_contact.p.friction != ContactParameters::Friction::anchor) return;
    const ContactParameters& c = stone_contact.p;
    std::size_t i = 0;
    for (SimTK::MobilizedBodyIndex b : {left, right}) {
      const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
      for (const Eigen::Vector3d& station : corner_stations) {
        std::optional<Eigen::Vector2d>& anchor = anchors[i++];
        const Eigen::Vector3d low = e3(mb.findStationLocationInGround(st, simbody::v3(station))) -
                                    Eigen::Vector3d(0, 0, c.sphere_radius);
        const double delta = stone_contact.depth(low);
        if (delta <= 0.0) {
          anchor.reset();
          continue;
        }
        if (!anchor) {
          anchor = low.head<2>();
          continue;
        }
        const Eigen::Vector2d d = low.head<2>() - *anchor;
        const double fn = stone_contact.normal(delta, e3(mb.findStationVelocityInGround(st, simbody::v3(station))));
        if (c.anchor_stiffness * d.norm() > c.static_friction * fn)
          *anchor = low.head<2>() - d.normalized() * (c.dynamic_friction * fn / c.anchor_stiffness);
      }
    }
  }

  WorldMeasurements measure() const {
    system.realize(state, SimTK::Stage::Dynamics);
    WorldMeasurements m;
    const SimTK::ContactSnapshot& active = tracker.getActiveContacts(state);
    for (int i = 0; i < contact.getNumContactForces(state); ++i) {
      const SimTK::ContactForce& cf = contact.getContactForce(state, i);
      const SimTK::Contact& c = active.getContactById(cf.getContactId());
      if (c.isEmpty()) continue;
      const SimTK::Vec3 f2 = cf.getForceOnSurface2()[1];
      const SimTK::MobilizedBodyIndex b1 = tracker.getMobilizedBody(c.getSurface1()).getMobilizedBodyIndex();
      const SimTK::MobilizedBodyIndex b2 = tracker.getMobilizedBody(c.getSurface2()).getMobilizedBodyIndex();
      if (b2 == left) m.left_force += e3(f2);
      if (b2 == right) m.right_force += e3(f2);
      if (b1 == left) m.left_force -= e3(f2);
      if (b1 == right) m.right_force -= e3(f2);
    }
    for_each_stone_force(state, [&](SimTK::MobilizedBodyIndex b, const Eigen::Vector3d&, const Eigen::Vector3d& f) {
      (b == left ? m.left_force : m.right_force) += f;
    });
    m.stop_torques = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joint_u.size()));
    if (!stops.empty()) {
      // Each stop's own generalized force, read rather than recomputed (Force::calcForceContribution, which zeroes
      // its outputs first: one call per stop, on its joint's u only).
      SimTK::Vector_<SimTK::SpatialVec> body;
      SimTK::Vector_<SimTK::Vec3> particles;
      SimTK::Vector mobility;
      for (std::size_t j = 0; j < stops.size(); ++j) {
        stops[j].calcForceContribution(state, body, particles, mobility);
        m.stop_torques(static_cast<Eigen::Index>(j)) = mobility[joint_u[j]];
      }
    }
    m.link_poses.reserve(links.size());
    for (SimTK::MobilizedBodyIndex b : links) m.link_poses.push_back(iso(matter.getMobilizedBody(b).getBodyTransform(state)));
    return m;
  }
};

SimbodyWorld::SimbodyWorld(const RobotModel& model, const WorldSetup& setup, const ArmLinks& arms)
    : impl_(std::make_unique<Impl>(model, setup, arms)) {}
SimbodyWorld::~SimbodyWorld() = default;

void SimbodyWorld::set_configuration(const Eigen::Isometry3d& base, const Eigen::VectorXd& joints) {
  Impl& s = *impl_;
  if (joints.size() != static_cast<Eigen::Index>(s.joint_q.size()))
    throw std::invalid_argument(std::string("SimbodyWorld: expected ")
                                    .append(std::to_string(s.joint_q.size()))
                                    .append(" joint angles, got ")
                                    .append(std::to_string(joints.size())));
  SimTK::Mat33 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = base.linear()(r, c);
  const SimTK::MobilizedBody& b = s.matter.getMobilizedBody(s.robot.base);
  b.setQToFitTransform(s.state, SimTK::Transform(SimTK::Rotation(R, true), simbody::v3(base.translation())));
  for (std::size_t j = 0; j < s.joint_q.size(); ++j) s.state.updQ()[s.joint_q[j]] = joints(static_cast<Eigen::Index>(j));
  s.state.updU() = 0.0;
  s.system.realize(s.state, SimTK::Stage::Position);
}

Eigen::Vector3d SimbodyWorld::center_of_mass() const {
  impl_->system.realize(impl_->state, SimTK::Stage::Position);
  return e3(impl_->matter.calcSystemMassCenterLocationInGround(impl_->state));
}

Eigen::Isometry3d SimbodyWorld::sole_pose(bool left) const {
  const Impl& s = *impl_;
  s.system.realize(s.state, SimTK::Stage::Position);
  const SimTK::MobilizedBody& mb = s.matter.getMobilizedBody(left ? s.left : s.right);
  Eigen::Isometry3d T = iso(mb.getBodyTransform(s.state));
  T.translation() = e3(mb.findStationLocationInGround(s.state, simbody::v3(s.setup.sole_center)));
  return T;
}

IntegratorStats SimbodyWorld::integrator_stats() const { return impl_->stats; }

const std::string& SimbodyWorld::integrator_failure() const { return impl_->integrator_failure; }

RobotState SimbodyWorld::robot_state(DynamicsRoute route) const { return impl_->read(route); }

void StoneForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                           SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  world_.for_each_stone_force(state, [&](SimTK::MobilizedBodyIndex b, const Eigen::Vector3d& point,
                                          const Eigen::Vector3d& f) {
    world_.matter.getMobilizedBody(b).applyForceToBodyPoint(state, simbody::v3(point), simbody::v3(f), body_forces);
  });
}

void ControlHandler::handleEvent(SimTK::State& state, SimTK::Real, bool& shouldTerminate) const {
  shouldTerminate = !apply(world_, state);
}

bool ControlHandler::apply(SimbodyWorld::Impl& w, SimTK::State& state) {
  // read() and measure() work on w.state: the integrator's state is swapped in for them and swapped back by a guard,
  // also when they or the controller throw (issue 15) — otherwise the world kept the integrator's state and the
  // integrator the world's.
  struct SwapBack {
    SimTK::State& a;
    SimTK::State& b;
    ~SwapBack() { std::swap(a, b); }
  };
  bool go = false;
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(w.joint_u.size()));
  {
    std::swap(w.state, state);
    const SwapBack guard{w.state, state};
    const auto t0 = std::chrono::steady_clock::now();
    const RobotState rs = w.read();
    const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    WorldMeasurements m = w.measure();
    m.read_seconds = read_seconds;
    w.move_anchors(w.state);  // for the step to the next tick (the forces measured were the last step's)
    try {
      go = w.control(rs, m, tau);
    } catch (...) {
      w.control_threw = true;  // run() rethrows what the controller threw, and reports only the integrator's own failures
      throw;
    }
  }
  SimTK::Vector f(w.nu, 0.0);
  for (std::size_t j = 0; j < w.joint_u.size(); ++j) f[w.joint_u[j]] = tau(static_cast<Eigen::Index>(j));
  w.discrete.setAllMobilityForces(state, f);
  if (!w.setup.pushes.empty()) {
    // Pushes, held like the torques from this tick to the next: a force F (world) at the torso's mass centre c is
    // the spatial force [r × F; F] at the body origin, r = c − origin in the ground frame (window: Push::acting()).
    const Eigen::Vector3d push = push_force(w.setup.pushes, state.getTime());
    w.discrete.clearAllBodyForces(state);
    if (push.squaredNorm() > 0.0) {
      const SimTK::MobilizedBody& torso = w.matter.getMobilizedBody(w.torso);
      w.system.realize(state, SimTK::Stage::Position);
      const SimTK::Vec3 r = torso.getBodyRotation(state) * torso.getBodyMassCenterStation(state);
      const SimTK::Vec3 F = simbody::v3(push);
      w.discrete.setOneBodyForce(state, torso, SimTK::SpatialVec(r % F, F));
    }
  }
  return go;
}

double SimbodyWorld::run(double t_end, const ControlCallback& control) {
  Impl& s = *impl_;
  s.control = control;
  SimTK::State state = s.state;  // the configuration of set_configuration(), at rest, t = 0
  s.anchors.assign(s.anchors.size(), std::nullopt);  // a run starts without friction anchors (none from a last run)
  // The first tick at t = 0 (the periodic handler fires at period, 2·period, …).
  if (!ControlHandler::apply(s, state)) return 0.0;
  SimTK::SemiExplicitEuler2Integrator integ(s.system);
  integ.setAccuracy(s.setup.integrator_accuracy);
  SimTK::TimeStepper ts(s.system, integ);
  ts.initialize(state);
  s.control_threw = false;
  s.integrator_failure.clear();
  try {
    ts.stepTo(t_end);
  } catch (const std::exception& e) {
    // Simbody's integrator gives up (its step size collapses) on a state gone violent — a robot thrown by a push.
    // That ends the run where it got to; what the controller threw is the caller's to see.
    if (s.control_threw) throw;
    s.integrator_failure = e.what();
  }
  s.state = integ.getState();
  s.stats = {integ.getNumStepsTaken(), integ.getNumRealizations(), integ.getNumErrorTestFailures()};
  return s.state.getTime();
}

}  // namespace walkrun::detail
