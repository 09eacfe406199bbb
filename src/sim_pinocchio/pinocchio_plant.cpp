#include "lindelta/sim/pinocchio_plant.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include <pinocchio/algorithm/constrained-dynamics.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include "lindelta/sim/make_plant.hpp"

namespace lindelta::sim {
namespace pin = pinocchio;

namespace {

using Vec = Eigen::VectorXd;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using ConstraintModels = std::vector<pin::RigidConstraintModel, Eigen::aligned_allocator<pin::RigidConstraintModel>>;
using ConstraintDatas = std::vector<pin::RigidConstraintData, Eigen::aligned_allocator<pin::RigidConstraintData>>;

[[noreturn]] void bad(const std::string& urdf, const std::string& what) {
  throw std::invalid_argument("pinocchio engine: " + urdf + ": " + what);
}

// Pinocchio's parse of the URDF with the floating platform joint made a
// translation joint (the parallelograms keep its orientation); every body,
// frame and placement as parsed, scaled by `k` (sim.mass_mismatch).
pin::Model tree_from_urdf(const std::string& urdf, double k) {
  pin::Model parsed;
  try {
    pin::urdf::buildModel(urdf, parsed);
  } catch (const std::exception& e) {
    bad(urdf, std::string("Pinocchio cannot read it: ") + e.what());
  }
  pin::Model m;
  m.name = parsed.name;
  int floating = 0;
  for (pin::JointIndex j = 1; j < static_cast<pin::JointIndex>(parsed.njoints); ++j) {
    const bool free_flyer = parsed.joints[j].shortname() == pin::JointModelFreeFlyer::classname();
    floating += free_flyer;
    const pin::JointIndex id =
        free_flyer ? m.addJoint(parsed.parents[j], pin::JointModelTranslation(), parsed.jointPlacements[j], parsed.names[j])
                   : m.addJoint(parsed.parents[j], parsed.joints[j], parsed.jointPlacements[j], parsed.names[j]);
    if (id != j) bad(urdf, "unexpected joint order in Pinocchio's tree");
    const pin::Inertia& I = parsed.inertias[j];
    m.appendBodyToJoint(id, pin::Inertia(k * I.mass(), I.lever(), k * I.inertia().matrix()));
  }
  if (floating != 1) bad(urdf, "needs exactly one floating joint (the platform's), found " + std::to_string(floating));
  for (std::size_t f = 1; f < parsed.frames.size(); ++f) m.addFrame(parsed.frames[f], false);  // inertia already in
  if (m.nq != m.nv) bad(urdf, "a joint whose configuration is not its velocity (nq " + std::to_string(m.nq) + ")");
  return m;
}

pin::FrameIndex frame(const pin::Model& m, const std::string& urdf, const std::string& name) {
  if (!m.existFrame(name)) bad(urdf, "no link or frame '" + name + "'");
  return m.getFrameId(name);
}

}  // namespace

struct PinocchioPlant::Impl {
  // One constraint set per combination of braked sliders (bit i: slider i
  // welded to the world), each with its own Pinocchio workspace, all set up
  // once so that switching a brake allocates nothing.
  struct ConstraintSet {
    explicit ConstraintSet(const pin::Model& m) : data(m) {}
    ConstraintModels models;
    ConstraintDatas datas;
    pin::Data data;
    std::array<int, 3> weld{-1, -1, -1};  // index in models of slider i's weld
    pin::ProximalSettings settings;
  };

  std::string urdf;
  pin::Model model;
  std::array<pin::JointIndex, 3> rail{};
  std::array<int, 3> v_rail{};
  std::array<pin::FrameIndex, 3> tip{}, joint_pt{};
  pin::JointIndex platform = 0;
  std::array<double, 3> r{}, F_c{}, F_v{}, w_c{};
  std::vector<std::unique_ptr<ConstraintSet>> sets;
  pin::Data kin;
  Vec q, v, qs, vs, a1, a2, a3, a4, gen_tau, saved_q, saved_v;
  std::array<int, 9> free_idx{};
  Eigen::Matrix<double, 6, Eigen::Dynamic> Jf;
  Eigen::Matrix<double, 9, Eigen::Dynamic> K;
  Locks welded{false, false, false};
  ClosureDrift drift;
  double drift_sq = 0;
  Vec3 P = Vec3::Zero();

  Impl(const Robot& machine, const PlantConfig& sim, const std::string& file);
  void add_closures(ConstraintModels& models) const;
  Status derivative(const Vec& qq, const Vec& vv, const Vec3& tau, ConstraintSet& set, Vec& acc) noexcept;
  Status assemble(const Vec3& d) noexcept;
  Status solve_velocity(const Vec3& d_dot) noexcept;
  void closure_jacobian(const Vec& qq) noexcept;
  double closure_error(Vec9& e) noexcept;
  void weld_at_current_pose(int i) noexcept;
  void measure() noexcept;
};

PinocchioPlant::Impl::Impl(const Robot& machine, const PlantConfig& sim, const std::string& file)
    : urdf(file), model(tree_from_urdf(file, 1.0 + sim.mass_mismatch)) {
  for (int i = 0; i < 3; ++i) {
    const std::string k = std::to_string(i + 1);
    if (!model.existJointName("rail_" + k)) bad(urdf, "no joint 'rail_" + k + "'");
    rail[i] = model.getJointId("rail_" + k);
    if (model.joints[rail[i]].nv() != 1) bad(urdf, "rail_" + k + " is not a prismatic joint");
    v_rail[i] = model.joints[rail[i]].idx_v();
    tip[i] = frame(model, urdf, "link_" + k + "_tip");
    joint_pt[i] = frame(model, urdf, "platform_joint_" + k);
    const Drive& dr = machine.drive[i];
    if (!(dr.r > 0)) bad(urdf, "axis " + k + ": pulley radius must be > 0");
    r[i] = dr.r;
    F_c[i] = dr.F_c;
    F_v[i] = dr.F_v;
    w_c[i] = dr.w_c;
    model.armature[v_rail[i]] += dr.J_m / (dr.r * dr.r);  // the rotor, seen at the slider
  }
  platform = model.frames[frame(model, urdf, "platform")].parentJoint;
  if (model.joints[platform].shortname() != pin::JointModelTranslation::classname())
    bad(urdf, "the link 'platform' must hang from the floating joint");
  // The payload: a point mass at the platform centre P.
  if (machine.m_load > 0) model.appendBodyToJoint(platform, pin::Inertia(machine.m_load, Vec3::Zero(), Mat3::Zero()));
  model.gravity = pin::Motion(machine.g, Vec3::Zero());
  if (model.nv != 12) bad(urdf, "Pinocchio's tree has " + std::to_string(model.nv) + " degrees of freedom, expected 12");
  int n = 0;
  for (int j = 0; j < model.nv; ++j)
    if (j != v_rail[0] && j != v_rail[1] && j != v_rail[2]) free_idx[n++] = j;

  kin = pin::Data(model);  // before any constraint set-up: a plain copy is fine here
  for (Vec* x : {&q, &v, &qs, &vs, &a1, &a2, &a3, &a4, &gen_tau, &saved_q, &saved_v}) *x = Vec::Zero(model.nv);
  q = pin::neutral(model);
  Jf.setZero(6, model.nv);
  K.setZero(9, model.nv);
  // Each set is built in place: a pin::Data must not be copied once its
  // constraint Cholesky is set up (the copy's views would point into the original).
  for (int mask = 0; mask < 8; ++mask) {
    auto set = std::make_unique<ConstraintSet>(model);
    add_closures(set->models);
    for (int i = 0; i < 3; ++i) {
      if (!(mask & (1 << i))) continue;
      set->weld[i] = static_cast<int>(set->models.size());
      set->models.emplace_back(pin::CONTACT_3D, model, rail[i], pin::SE3::Identity(), 0, pin::SE3::Identity(), pin::LOCAL);
    }
    for (const auto& cm : set->models) set->datas.emplace_back(cm);
    pin::initConstraintDynamics(model, set->data, set->models, set->datas);
    // A weld of a prismatic joint's point repeats the joint's own constraint
    // (rank 1 of 3): the proximal iterations need mu > 0 there.
    set->settings = mask ? pin::ProximalSettings(1e-12, 1e-8, 20) : pin::ProximalSettings(1e-12, 0.0, 1);
    sets.push_back(std::move(set));
  }
}

void PinocchioPlant::Impl::add_closures(ConstraintModels& models) const {
  for (int i = 0; i < 3; ++i) {
    const pin::Frame& a = model.frames[tip[i]];
    const pin::Frame& b = model.frames[joint_pt[i]];
    pin::RigidConstraintModel cm(pin::CONTACT_3D, model, a.parentJoint, a.placement, b.parentJoint, b.placement,
                                 pin::LOCAL);
    // Baumgarte: the closure error obeys ë + Kd ė + Kp e = 0, critically damped
    // at 200 rad/s (well inside RK4's stability at a 0.1 ms substep).
    cm.baumgarte_corrector_parameters().Kp = 200.0 * 200.0;
    cm.baumgarte_corrector_parameters().Kd = 2.0 * 200.0;
    models.push_back(cm);
  }
}

Status PinocchioPlant::Impl::derivative(const Vec& qq, const Vec& vv, const Vec3& tau, ConstraintSet& set,
                                        Vec& acc) noexcept {
  gen_tau.setZero();
  for (int i = 0; i < 3; ++i) {
    const double w = vv[v_rail[i]] / r[i];  // motor speed θ̇
    const double friction = (F_c[i] > 0 ? F_c[i] * std::tanh(w / w_c[i]) : 0.0) + F_v[i] * w;
    gen_tau[v_rail[i]] = (tau[i] - friction) / r[i];
  }
  pin::constraintDynamics(model, set.data, qq, vv, gen_tau, set.models, set.datas, set.settings);
  acc = set.data.ddq;
  return acc.allFinite() ? Status::Ok : Status::Singular;
}

void PinocchioPlant::Impl::closure_jacobian(const Vec& qq) noexcept {
  pin::computeJointJacobians(model, kin, qq);
  pin::updateFramePlacements(model, kin);
  for (int i = 0; i < 3; ++i) {
    Jf.setZero();
    pin::getFrameJacobian(model, kin, tip[i], pin::LOCAL_WORLD_ALIGNED, Jf);
    K.middleRows<3>(3 * i) = Jf.topRows<3>();
    Jf.setZero();
    pin::getFrameJacobian(model, kin, joint_pt[i], pin::LOCAL_WORLD_ALIGNED, Jf);
    K.middleRows<3>(3 * i) -= Jf.topRows<3>();
  }
}

// tip_i − platform_joint_i at kin's frame placements; returns the largest.
double PinocchioPlant::Impl::closure_error(Vec9& e) noexcept {
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    e.segment<3>(3 * i) = kin.oMf[tip[i]].translation() - kin.oMf[joint_pt[i]].translation();
    worst = std::max(worst, e.segment<3>(3 * i).norm());
  }
  return worst;
}

// The loops closed by damped Newton steps on the 9 coordinates other than
// the sliders, from the URDF's neutral pose (links hanging below the sliders: the
// assembly the controller's model uses too).
Status PinocchioPlant::Impl::assemble(const Vec3& d) noexcept {
  if (!d.allFinite()) return Status::NonFinite;
  q = pin::neutral(model);
  for (int i = 0; i < 3; ++i) q[model.joints[rail[i]].idx_q()] = d[i];
  Vec9 e;
  Mat9 Kf;
  for (int it = 0; it < 50; ++it) {
    closure_jacobian(q);
    if (closure_error(e) < 1e-13) return Status::Ok;
    for (int c = 0; c < 9; ++c) Kf.col(c) = K.col(free_idx[c]);
    // Levenberg–Marquardt: the neutral pose (rods vertical) is a singular
    // point of the closures (no tip moves vertically), so plain Newton cannot start there.
    const double lambda = 1e-4 * std::min(1.0, e.cwiseAbs().maxCoeff());
    const Mat9 A = Kf.transpose() * Kf + lambda * Mat9::Identity();
    const Vec9 step = A.ldlt().solve(-Kf.transpose() * e);
    if (!step.allFinite()) return Status::Inconsistent;
    // Damped: never turn a joint by more than 0.2 rad (or move 0.1 m) at once.
    const double scale = std::min(1.0, 0.2 / std::max(step.cwiseAbs().maxCoeff(), 1e-300));
    for (int c = 0; c < 9; ++c) q[free_idx[c]] += scale * step[c];
  }
  return Status::Inconsistent;
}

// The other 9 velocities from the sliders' by the closures: K v = 0.
Status PinocchioPlant::Impl::solve_velocity(const Vec3& d_dot) noexcept {
  closure_jacobian(q);
  Mat9 Kf;
  for (int c = 0; c < 9; ++c) Kf.col(c) = K.col(free_idx[c]);
  Vec9 rhs = Vec9::Zero();
  v.setZero();
  for (int i = 0; i < 3; ++i) {
    v[v_rail[i]] = d_dot[i];
    rhs -= K.col(v_rail[i]) * d_dot[i];
  }
  const Vec9 vf = Eigen::PartialPivLU<Mat9>(Kf).solve(rhs);
  if (!vf.allFinite()) return Status::Singular;
  for (int c = 0; c < 9; ++c) v[free_idx[c]] = vf[c];
  return Status::Ok;
}

void PinocchioPlant::Impl::weld_at_current_pose(int i) noexcept {
  pin::forwardKinematics(model, kin, q);
  for (auto& s : sets)
    if (s->weld[i] >= 0) s->models[static_cast<std::size_t>(s->weld[i])].joint2_placement = kin.oMi[rail[i]];
}

// The loop-closure residual at the end of a period.
void PinocchioPlant::Impl::measure() noexcept {
  pin::forwardKinematics(model, kin, q, v);
  pin::updateFramePlacements(model, kin);
  Vec9 e;
  const double worst = closure_error(e);
  double vel = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 dv = pin::getFrameVelocity(model, kin, tip[i], pin::LOCAL_WORLD_ALIGNED).linear() -
                    pin::getFrameVelocity(model, kin, joint_pt[i], pin::LOCAL_WORLD_ALIGNED).linear();
    vel = std::max(vel, dv.norm());
  }
  drift.max_position = std::max(drift.max_position, worst);
  drift.max_velocity = std::max(drift.max_velocity, vel);
  drift_sq += e.squaredNorm() / 3.0;
  ++drift.samples;
  drift.rms_position = std::sqrt(drift_sq / static_cast<double>(drift.samples));
  P = kin.oMi[platform].translation();
}

PinocchioPlant::PinocchioPlant(const Robot& model, const PlantConfig& sim,
                               const std::array<canopen::AxisConfig, 3>& axes, const std::string& urdf)
    : Plant(plant_robot(model, sim), sim, axes), impl_(std::make_unique<Impl>(robot_, sim_, urdf)) {}

PinocchioPlant::~PinocchioPlant() = default;

Vec3 PinocchioPlant::platform() const noexcept { return impl_->P; }
ClosureDrift PinocchioPlant::drift() const noexcept { return impl_->drift; }

Status PinocchioPlant::place(const Vec3& d) noexcept {
  Impl& m = *impl_;
  const Status st = m.assemble(d);
  m.v.setZero();
  m.welded = {false, false, false};
  m.drift = {};
  m.drift_sq = 0;
  pin::forwardKinematics(m.model, m.kin, m.q);
  m.P = m.kin.oMi[m.platform].translation();
  return st;
}

Status PinocchioPlant::advance(double h, const Vec3& tau, const Locks& locked, Vec3& d, Vec3& dd) noexcept {
  Impl& m = *impl_;
  int mask = 0;
  bool newly = false;
  for (int i = 0; i < 3; ++i) {
    if (locked[i] && !m.welded[i]) m.weld_at_current_pose(i), newly = true;
    m.welded[i] = locked[i];
    if (locked[i]) mask |= 1 << i;
  }
  if (newly) {
    // A brake stops its slider at once: the rest of the mechanism's velocity
    // follows through the closures (else the loops would open at that speed).
    Vec3 sliders;
    for (int i = 0; i < 3; ++i) sliders[i] = locked[i] ? 0.0 : m.v[m.v_rail[i]];
    if (m.solve_velocity(sliders) != Status::Ok) return Status::Singular;
  }
  Impl::ConstraintSet& set = *m.sets[static_cast<std::size_t>(mask)];
  // RK4 on (q, v) with the drives' torque held over the substep (q lives in R^n here).
  Status st = m.derivative(m.q, m.v, tau, set, m.a1);
  m.qs = m.q + 0.5 * h * m.v;
  m.vs = m.v + 0.5 * h * m.a1;
  if (st == Status::Ok) st = m.derivative(m.qs, m.vs, tau, set, m.a2);
  m.qs = m.q + 0.5 * h * m.v + 0.25 * h * h * m.a1;
  m.vs = m.v + 0.5 * h * m.a2;
  if (st == Status::Ok) st = m.derivative(m.qs, m.vs, tau, set, m.a3);
  m.qs = m.q + h * m.v + 0.5 * h * h * m.a2;
  m.vs = m.v + h * m.a3;
  if (st == Status::Ok) st = m.derivative(m.qs, m.vs, tau, set, m.a4);
  if (st != Status::Ok) return st;
  m.q += h * m.v + (h * h / 6.0) * (m.a1 + m.a2 + m.a3);
  m.v += (h / 6.0) * (m.a1 + 2.0 * m.a2 + 2.0 * m.a3 + m.a4);
  for (int i = 0; i < 3; ++i) {
    d[i] = m.q[m.model.joints[m.rail[i]].idx_q()];
    dd[i] = m.v[m.v_rail[i]];
  }
  return Status::Ok;
}

void PinocchioPlant::period_done() noexcept { impl_->measure(); }

Status PinocchioPlant::slider_accelerations(const Vec3& d, const Vec3& d_dot, const Vec3& tau,
                                            Vec3& d_ddot) noexcept {
  Impl& m = *impl_;
  m.saved_q = m.q;
  m.saved_v = m.v;
  Status st = m.assemble(d);
  if (st == Status::Ok) st = m.solve_velocity(d_dot);
  if (st == Status::Ok) st = m.derivative(m.q, m.v, tau, *m.sets[0], m.a1);
  for (int i = 0; i < 3; ++i) d_ddot[i] = m.a1[m.v_rail[i]];
  m.q = m.saved_q;
  m.v = m.saved_v;
  return st;
}

void use_pinocchio_engine() noexcept {
  register_engine(Engine::Pinocchio, [](const Robot& model, const PlantConfig& sim,
                                        const std::array<canopen::AxisConfig, 3>& axes,
                                        const std::string& urdf) -> std::unique_ptr<Plant> {
    return std::make_unique<PinocchioPlant>(model, sim, axes, urdf);
  });
}

}  // namespace lindelta::sim
