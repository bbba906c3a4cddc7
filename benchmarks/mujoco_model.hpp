/// \file mujoco_model.hpp
/// \brief The same four-body vehicle in MuJoCo (peer for the benchmarks), the state map
///        acuav -> MuJoCo and the acceleration map MuJoCo -> acuav.
///
/// Model (MJCF built from an acuav::Model, every number printed with 17 digits):
///  - B1: a free joint; body frame origin at the base point B, inertial at C1 = (0, 0, c1).
///  - B2: child of B1 at Q = (0, 0, l0) with TWO hinges in one body, declared z then y. MuJoCo
///    composes the joints of a body in declaration order, xquat = xquat_parent * R_z(phi3) *
///    R_y(phi2), which is C12 = Rz(phi3) Ry(phi2) of Eq. (2.10); no massless intermediate body
///    is needed (the cross-link Bc of the thesis is massless anyway).
///  - B3, B4: children of B2 at P1 = (0, 0, h0), P2 = (0, 0, h0 + h1), one z hinge each.
///  - Inertia: diaginertia J_k1 J_k2 J_k3 about the mass centre in the body frame. MuJoCo
///    rejects Table 6.1's rotor inertia (erratum 5: J31 + J32 < J33), so the comparison uses a
///    consistent set for BOTH engines: consistentModel() below.
///  - Loads: the aerodynamic loads of acuav become xfrc_applied (world-frame force and torque at
///    the body's mass centre); the actuation Q becomes qfrc_applied on the hinge it drives.
///  - Options: gravity 0 0 -g; contact, the constraint solver, equality, friction loss and
///    joint limits are disabled. The model has none of these elements, so this only skips empty
///    stages of mj_forward; passive forces, actuation and sensors stay enabled (all empty).
///
/// Coordinates: qpos = [x y z, quat(w x y z) of C01, phi3, phi2, theta3, theta4] (nq = 11),
/// qvel = [v_B in F0, omega_1 in F1, phi3d, phi2d, theta3d, theta4d] (nv = 10). The free joint's
/// linear velocity is world-frame, its angular velocity body-frame (MuJoCo's convention).
/// So qacc[0..2] = (xdd, ydd, zdd) directly, qacc[3..5] = alpha_1 in F1, and the Euler-angle
/// accelerations follow from alpha_1 = E(phi1', phi2') [phi1'dd phi2'dd phi3'dd] + alpha0_1
/// (Eq. 2.56; E = Omega_1(:, roll..yaw)): [phi'dd] = E^-1 (alpha_1 - alpha0_1).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "acuav/acuav.hpp"

namespace acuav_bench {

/// Table 6.1 with a physically consistent rotor inertia (erratum 5): J31 = J32 = J33 / 2 + 1e-7
/// (and the same for B4), so that J31 + J32 > J33. Used by both engines in every comparison.
inline acuav::Model consistentModel() {
  return acuav::Model().with([](acuav::ModelParameters& p) {
    p.J31 = p.J32 = 0.5 * p.J33 + 1e-7;
    p.J41 = p.J42 = 0.5 * p.J43 + 1e-7;
  });
}

/// The MJCF text of the vehicle for an acuav model.
inline std::string mjcf(const acuav::Model& m) {
  std::ostringstream x;
  x.precision(17);
  auto inertial = [&](double pz, double mass, double a, double b, double c) {
    x << "<inertial pos='0 0 " << pz << "' mass='" << mass << "' diaginertia='" << a << " " << b
      << " " << c << "'/>";
  };
  x << "<mujoco model='acuav'>"
    << "<compiler angle='radian' inertiafromgeom='false'/>"
    << "<option timestep='0.001' gravity='0 0 " << -m.g() << "' integrator='Euler'>"
    << "<flag contact='disable' constraint='disable' equality='disable' frictionloss='disable'"
    << " limit='disable'/></option>"
    << "<worldbody><body name='B1' pos='0 0 0'><freejoint name='base'/>";
  inertial(m.c1(), m.m1(), m.J11(), m.J12(), m.J13());
  x << "<body name='B2' pos='0 0 " << m.l0() << "'>"
    << "<joint name='phi3' type='hinge' axis='0 0 1'/><joint name='phi2' type='hinge' axis='0 1 0'/>";
  inertial(m.c2(), m.m2(), m.J21(), m.J22(), m.J23());
  x << "<body name='B3' pos='0 0 " << m.h0() << "'><joint name='theta3' type='hinge' axis='0 0 1'/>";
  inertial(0.0, m.m3(), m.J31(), m.J32(), m.J33());
  x << "</body><body name='B4' pos='0 0 " << m.h0() + m.h1() << "'>"
    << "<joint name='theta4' type='hinge' axis='0 0 1'/>";
  inertial(0.0, m.m4(), m.J41(), m.J42(), m.J43());
  x << "</body></body></body></worldbody></mujoco>";
  return x.str();
}

/// Owns an mjModel and an mjData built from mjcf(model).
class MujocoPeer {
 public:
  explicit MujocoPeer(const acuav::Model& model) {
    const std::string xml = mjcf(model);
    auto vfs = std::make_unique<mjVFS>();  // ~2 MB: keep it off the stack
    mj_defaultVFS(vfs.get());
    const char* name = "acuav.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
      throw std::runtime_error("MuJoCo: cannot create the in-memory MJCF file");
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
    char err[1000] = "";
    m_ = mj_loadXML(name, vfs.get(), err, sizeof err);
    mj_deleteVFS(vfs.get());
    if (!m_) throw std::runtime_error(std::string("MuJoCo rejected the model: ") + err);
    if (m_->nq != 11 || m_->nv != 10 || m_->nbody != 5)
      throw std::runtime_error("MuJoCo model: unexpected nq/nv/nbody");
    d_ = mj_makeData(m_);
  }
  ~MujocoPeer() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MujocoPeer(const MujocoPeer&) = delete;
  MujocoPeer& operator=(const MujocoPeer&) = delete;

  const mjModel* model() const { return m_; }
  mjData* data() { return d_; }

  /// Sets qpos, qvel, qfrc_applied (actuation) and xfrc_applied (acuav's aerodynamic loads, or
  /// zero) from an acuav state. `kin` and `loads` must belong to (q, qd).
  void setState(const acuav::VecQ<double>& q, const acuav::VecQ<double>& qd,
                const acuav::VecTau<double>& Q, const acuav::KinematicsTpl<double>& kin,
                const acuav::LoadsTpl<double>* loads) {
    using namespace acuav;
    const Eigen::Quaterniond quat(kin.C01);
    for (int i = 0; i < 3; ++i) d_->qpos[i] = q[i];
    d_->qpos[3] = quat.w();
    d_->qpos[4] = quat.x();
    d_->qpos[5] = quat.y();
    d_->qpos[6] = quat.z();
    d_->qpos[7] = q[kPhi3];
    d_->qpos[8] = q[kPhi2];
    d_->qpos[9] = q[kTheta3];
    d_->qpos[10] = q[kTheta4];
    const Eigen::Vector3d w1 = kin.omega[kB1];
    for (int i = 0; i < 3; ++i) {
      d_->qvel[i] = qd[i];
      d_->qvel[3 + i] = w1[i];
    }
    d_->qvel[6] = qd[kPhi3];
    d_->qvel[7] = qd[kPhi2];
    d_->qvel[8] = qd[kTheta3];
    d_->qvel[9] = qd[kTheta4];
    mju_zero(d_->qfrc_applied, m_->nv);
    d_->qfrc_applied[6] = Q[kT1c3];
    d_->qfrc_applied[7] = Q[kTc22];
    d_->qfrc_applied[8] = Q[kT233];
    d_->qfrc_applied[9] = Q[kT243];
    mju_zero(d_->xfrc_applied, 6 * m_->nbody);
    if (loads) {
      for (int b = 0; b < 4; ++b) {
        const Eigen::Matrix3d& C = b == kB1 ? kin.C01 : kin.C02;
        const Eigen::Vector3d F = C * loads->force[b], M = C * loads->moment[b];
        for (int i = 0; i < 3; ++i) {
          d_->xfrc_applied[6 * (b + 1) + i] = F[i];
          d_->xfrc_applied[6 * (b + 1) + 3 + i] = M[i];
        }
      }
    }
  }

  /// MuJoCo's qacc as acuav's qdd (see the file comment). `kin` must belong to the state set.
  acuav::VecQ<double> qddFromQacc(const acuav::KinematicsTpl<double>& kin) const {
    using namespace acuav;
    VecQ<double> qdd;
    for (int i = 0; i < 3; ++i) qdd[i] = d_->qacc[i];
    const Eigen::Vector3d alpha1(d_->qacc[3], d_->qacc[4], d_->qacc[5]);
    const Eigen::Matrix3d E = kin.Omega[kB1].middleCols<3>(kRoll);
    qdd.segment<3>(kRoll) = E.lu().solve(alpha1 - kin.alpha0[kB1]);
    qdd[kPhi3] = d_->qacc[6];
    qdd[kPhi2] = d_->qacc[7];
    qdd[kTheta3] = d_->qacc[8];
    qdd[kTheta4] = d_->qacc[9];
    return qdd;
  }

 private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

}  // namespace acuav_bench
