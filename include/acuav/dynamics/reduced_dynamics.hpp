/// \file reduced_dynamics.hpp
/// \brief Reduced direct dynamics: the 10x10 mass-matrix form M(q) qdd = h(q, qd) + S Q, obtained
///        by projecting the Newton-Euler equations of Section 3.4 onto the influence
///        coefficients (Kane's equations). This is the hot path: forwardDynamics()
///        (structured_solve.hpp) takes qdd from it, and the integrators call it at every right-hand side; reducedDynamics() alone gives qdd
///        without the reactions R.
///
/// With the resolution frames of Section 3.4 (B1 in F1, B2..B4 in F2) and, for every massive body
/// k, the known force f_k and moment n_k of the right-hand side of Eq. (3.85),
///
///   f_k = m_k (g_k - a0_k) + F_k                      (gravity, bias and aerodynamic force)
///   n_k = M_k - J_k alpha0_k - omega_k x J_k omega_k  (aerodynamic moment, bias, gyroscopic)
///
/// Kane's equations read
///
///   M = sum_k  m_k V_k^T V_k + Omega_k^T J_k Omega_k                                  (10x10)
///   h = sum_k  V_k^T f_k + Omega_k^T n_k,          M qdd = h + S Q.
///
/// The reactions R do no virtual work: each is a pair of equal and opposite loads at a common
/// point, and its moment components are orthogonal to the relative rotation axis of the joint
/// (M1c has no u3^(1) part, Mc2 no u2^(2) part, M23 and M24 no u3^(2) part). The actuation maps
/// onto the joint coordinates it drives, S Q = T1c3 e_phi3 + Tc22 e_phi2 + T233 e_theta3 +
/// T243 e_theta4. tests/test_reduced_dynamics.cpp checks all three statements numerically
/// against the 30x30 matrices of newton_euler.hpp (the projection P [N -D] = [M 0], P A = S).
///
/// Structure used (the zeros of Omega_k and V_k):
///  - V_k(:, x..z) = C_k0 (rotation to the resolution frame), so M_tt = m I exactly, and the
///    translational block M_ta = sum_k m_k C_0k V_k(:, a) is the momentum of the unit rates;
///  - Omega_k and V_k are zero in the translation columns (Omega) and in the rotor columns (V);
///    B1 has no phi2, phi3 columns;
///  - B3, B4 are axisymmetric and resolved in F2: Omega_3 = Omega_2 + u3 e_theta3^T, so the rotor
///    rows of M are J33 (Omega_2 row 3) and the rotor block is diag(J33, J43).
/// The solve eliminates the translations (scalar block m I) and the rotors (diagonal block) and
/// factorises the remaining 5x5 Schur complement (roll, pitch, yaw, phi2, phi3) with a
/// fixed-size Cholesky (LL^T). That Schur complement is built directly from the two-body
/// (B1 + upper assembly) form of the kinetic energy, so reducedDynamics() never forms the 10x10
/// M; computeMassMatrix() and computeGeneralizedForces() give M and h for users who want them.
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "acuav/data.hpp"
#include "acuav/dynamics/checks.hpp"
#include "acuav/dynamics/newton_euler.hpp"

namespace acuav {

template <typename S> using MatQ = Eigen::Matrix<S, kNq, kNq>;  ///< 10x10, e.g. the mass matrix

/// The masses m1..m4 and the principal inertias (J_k1, J_k2, J_k3) of B1..B4, in body order.
template <typename S> std::array<S, 4> bodyMasses(const ModelTpl<S>& m) { return {m.m1(), m.m2(), m.m3(), m.m4()}; }
template <typename S> std::array<Vec3<S>, 4> bodyInertias(const ModelTpl<S>& m) {
  return {Vec3<S>(m.J11(), m.J12(), m.J13()), Vec3<S>(m.J21(), m.J22(), m.J23()), Vec3<S>(m.J31(), m.J32(), m.J33()),
          Vec3<S>(m.J41(), m.J42(), m.J43())};
}

/// computeBodyLoads() with the velocity terms and loads in a scalar SV of their own (SV = SP, or
/// a dual number over the double position part `k`: computeVelocityTerms()); `k` gives the
/// rotations only.
template <typename SP, typename SV>
void computeBodyLoadsFrom(const ModelTpl<SP>& m, const KinematicsTpl<SP>& k,
                          const std::array<Vec3<SV>, 4>& omega, const std::array<Vec3<SV>, 4>& alpha0,
                          const std::array<Vec3<SV>, 4>& a0, const LoadsTpl<SV>& L,
                          std::array<Vec3<SV>, 4>& f, std::array<Vec3<SV>, 4>& n) {
  const std::array<SP, 4> mass = bodyMasses(m);
  const std::array<Vec3<SP>, 4> J = bodyInertias(m);
  // Gravity -g u3^(0): the third row of C01 (B1) or C02 (B2..B4), Eq. (3.7) with erratum 2.
  const Vec3<SP> g1 = -m.g() * k.C01.row(2).transpose();
  const Vec3<SP> g2 = -m.g() * k.C02.row(2).transpose();
  for (int b = 0; b < 4; ++b) {
    const Vec3<SV>& w = omega[b];
    const Vec3<SV> Jw = J[b].cwiseProduct(w);
    f[b] = mass[b] * ((b == kB1 ? g1 : g2) - a0[b]) + L.force[b];
    n[b] = L.moment[b] - J[b].cwiseProduct(alpha0[b]) - w.cross(Jw);
  }
}

/// The known force f_k and moment n_k of each massive body (the right-hand side of Eq. 3.85
/// without reactions and actuation), in the body's resolution frame.
template <typename S>
void computeBodyLoads(const ModelTpl<S>& m, const KinematicsTpl<S>& k, const LoadsTpl<S>& L,
                      std::array<Vec3<S>, 4>& f, std::array<Vec3<S>, 4>& n) {
  computeBodyLoadsFrom(m, k, k.omega, k.alpha0, k.a0, L, f, n);
}

/// The mass matrix M = sum_k m_k V_k^T V_k + Omega_k^T J_k Omega_k (10x10, symmetric), built
/// block by block from the zero structure of the influence coefficients (see the file comment).
template <typename S>
void computeMassMatrix(const ModelTpl<S>& m, const KinematicsTpl<S>& k, MatQ<S>& M) {
  using Mat3x5 = Eigen::Matrix<S, 3, kNa>;
  using Mat5 = Eigen::Matrix<S, kNa, kNa>;
  const Mat3x10<S>& V1 = k.V[kB1];
  const Mat3x10<S>& W1 = k.Omega[kB1];
  const Mat3x10<S>& W2 = k.Omega[kB2];
  const std::array<S, 3> mu = {m.m2(), m.m3(), m.m4()};

  // B1: columns roll, pitch, yaw only.
  const Mat3<S> V1a = V1.template middleCols<3>(kRoll);
  const Mat3<S> E1 = W1.template middleCols<3>(kRoll);
  Mat5 Maa = Mat5::Zero();
  Maa.template topLeftCorner<3, 3>().noalias() = (m.m1() * V1a.transpose()) * V1a;
  Maa.template topLeftCorner<3, 3>().noalias() +=
      E1.transpose() * (Vec3<S>(m.J11(), m.J12(), m.J13()).asDiagonal() * E1);
  // B2..B4: columns roll .. phi3 (V) and the platform's Omega_2 for all three (rotor spin apart).
  Mat3x5 sumV = Mat3x5::Zero();  // sum_k m_k V_k(:, a), resolved in F2
  for (int b = 1; b < 4; ++b) {
    const Mat3x5 Va = k.V[b].template middleCols<kNa>(kRoll);
    const Mat3x5 mVa = mu[b - 1] * Va;
    Maa.noalias() += Va.transpose() * mVa;
    sumV += mVa;
  }
  const Mat3x5 W2a = W2.template middleCols<kNa>(kRoll);
  const Vec3<S> JU(m.J21() + m.J31() + m.J41(), m.J22() + m.J32() + m.J42(), m.J23() + m.J33() + m.J43());
  Maa.noalias() += W2a.transpose() * (JU.asDiagonal() * W2a);

  M.setZero();
  M.template topLeftCorner<3, 3>().diagonal().setConstant(m.totalMass());
  Mat3x5 Mta;
  Mta.template leftCols<3>().noalias() = k.C01 * (m.m1() * V1a);
  Mta.template rightCols<2>().setZero();
  Mta.noalias() += k.C02 * sumV;
  M.template block<3, kNa>(0, kRoll) = Mta;
  M.template block<kNa, 3>(kRoll, 0) = Mta.transpose();
  M.template block<kNa, kNa>(kRoll, kRoll) = Maa;
  // Rotors: Omega_3 = Omega_2 + u3 e_theta3^T, J3 axisymmetric.
  const Eigen::Matrix<S, 1, kNa> w = W2.template block<1, kNa>(2, kRoll);
  M.template block<1, kNa>(kTheta3, kRoll) = m.J33() * w;
  M.template block<1, kNa>(kTheta4, kRoll) = m.J43() * w;
  M.template block<kNa, 1>(kRoll, kTheta3) = m.J33() * w.transpose();
  M.template block<kNa, 1>(kRoll, kTheta4) = m.J43() * w.transpose();
  M(kTheta3, kTheta3) = m.J33();
  M(kTheta4, kTheta4) = m.J43();
}

/// The generalized forces h = sum_k V_k^T f_k + Omega_k^T n_k (without the actuation S Q).
template <typename S>
void computeGeneralizedForces(const KinematicsTpl<S>& k, const std::array<Vec3<S>, 4>& f,
                              const std::array<Vec3<S>, 4>& n, VecQ<S>& h) {
  const Vec3<S> fU = f[kB2] + f[kB3] + f[kB4];  // B2..B4 share V(:, x..z) = C20
  h.template head<3>().noalias() = k.C01 * f[kB1];
  h.template head<3>().noalias() += k.C02 * fU;
  const Vec3<S> nU = n[kB2] + n[kB3] + n[kB4];  // and Omega(:, roll..phi3) = Omega_2
  Eigen::Matrix<S, kNa, 1> ha;
  ha.noalias() = k.Omega[kB2].template middleCols<kNa>(kRoll).transpose() * nU;
  for (int b = 1; b < 4; ++b)
    ha.noalias() += k.V[b].template middleCols<kNa>(kRoll).transpose() * f[b];
  ha.template head<3>().noalias() += k.V[kB1].template middleCols<3>(kRoll).transpose() * f[kB1];
  ha.template head<3>().noalias() +=
      k.Omega[kB1].template middleCols<3>(kRoll).transpose() * n[kB1];
  h.template segment<kNa>(kRoll) = ha;
  h[kTheta3] = n[kB3][2];
  h[kTheta4] = n[kB4][2];
}

/// The generalized actuation S Q: T1c3 -> phi3, Tc22 -> phi2, T233 -> theta3, T243 -> theta4.
template <typename S> VecQ<S> generalizedActuation(const VecTau<S>& Q) {
  VecQ<S> sq = VecQ<S>::Zero();
  sq[kPhi3] = Q[kT1c3];
  sq[kPhi2] = Q[kTc22];
  sq[kTheta3] = Q[kT233];
  sq[kTheta4] = Q[kT243];
  return sq;
}

/// The actuation matrix S (10x4) of generalizedActuation().
template <typename S> Eigen::Matrix<S, kNq, kNQ> actuationMatrix() {
  Eigen::Matrix<S, kNq, kNQ> Sm = Eigen::Matrix<S, kNq, kNQ>::Zero();
  Sm(kPhi3, kT1c3) = S(1);
  Sm(kPhi2, kTc22) = S(1);
  Sm(kTheta3, kT233) = S(1);
  Sm(kTheta4, kT243) = S(1);
  return Sm;
}

/// Mass properties of the upper assembly B2 + B3 + B4 along its shaft u3^(2) (constant).
template <typename S> struct UpperAssemblyTpl {
  S mass;       ///< m2 + m3 + m4
  S d_com;      ///< distance Q -> its mass centre along u3^(2)
  S I_transverse;  ///< sum m_k (d_k - d_com)^2: transverse inertia of the point masses about it
  std::array<S, 3> d;  ///< Q -> C2, P1, P2
};

template <typename S> UpperAssemblyTpl<S> upperAssembly(const ModelTpl<S>& m) {
  UpperAssemblyTpl<S> u;
  u.d = {m.c2(), m.h0(), m.h0() + m.h1()};
  const std::array<S, 3> mu = {m.m2(), m.m3(), m.m4()};
  u.mass = m.m2() + m.m3() + m.m4();
  u.d_com = (mu[0] * u.d[0] + mu[1] * u.d[1] + mu[2] * u.d[2]) / u.mass;
  u.I_transverse = S(0);
  for (int b = 0; b < 3; ++b) u.I_transverse += mu[b] * (u.d[b] - u.d_com) * (u.d[b] - u.d_com);
  return u;
}

namespace detail {
/// In-place Cholesky factorisation A = L L^T of a fixed-size SPD matrix (lower triangle of A
/// read, L written there). Returns false on a non-positive (or NaN) pivot. Cheaper than
/// Eigen::LLT's factor + solve at N = 5 (LLT uses dynamic-size inner blocks and also computes
/// the L1 norm it keeps for rcond()); the callgrind counts are in docs/performance.md.
template <typename S, int N> bool choleskyInPlace(Eigen::Matrix<S, N, N>& A) {
  using std::sqrt;
  for (int j = 0; j < N; ++j) {
    S d = A(j, j);
    for (int k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    if (!(value(d) > 0.0)) return false;
    d = sqrt(d);
    A(j, j) = d;
    const S inv = S(1) / d;
    for (int i = j + 1; i < N; ++i) {
      S t = A(i, j);
      for (int k = 0; k < j; ++k) t -= A(i, k) * A(j, k);
      A(i, j) = t * inv;
    }
  }
  return true;
}

/// Solves L L^T x = b in place with the factor of choleskyInPlace().
template <typename S, int N>
void choleskySolveInPlace(const Eigen::Matrix<S, N, N>& L, Eigen::Matrix<S, N, 1>& b) {
  for (int i = 0; i < N; ++i) {
    S t = b[i];
    for (int k = 0; k < i; ++k) t -= L(i, k) * b[k];
    b[i] = t / L(i, i);
  }
  for (int i = N - 1; i >= 0; --i) {
    S t = b[i];
    for (int k = i + 1; k < N; ++k) t -= L(k, i) * b[k];
    b[i] = t / L(i, i);
  }
}

template <typename S> void requireFiniteResult(const VecQ<S>& qdd, const char* who) {
  for (int i = 0; i < kNq; ++i)
    if (!std::isfinite(value(qdd[i])))
      throw NonFiniteAccelerationError(std::string(who) + ": non-finite result (qdd[" +
                                       std::to_string(i) + "])", i, value(qdd[i]));
}

[[noreturn]] inline void throwNotPositiveDefinite() {
  throw SingularConfigurationError(
      "singular configuration: the mass matrix is not positive definite (Cholesky factorisation "
      "of its 5x5 attitude Schur complement failed, or the total mass, J33 or J43 is not positive)");
}
}  // namespace detail

/// The 5x5 Schur complement of M on the attitude coordinates (roll, pitch, yaw, phi2, phi3),
/// after eliminating the translations and the rotor spins, built directly (M is never formed):
///
///   S_aa = mu D^T D + E1^T J1 E1 + Omega_2a^T J_U Omega_2a
///
/// with mu = m1 mU / m (two-body reduced mass of B1 and the upper assembly U = B2 + B3 + B4),
/// D = V_1a - C12 V_Ua the relative velocity coefficients of C1 and U's mass centre (in F1),
/// E1 = Omega_1(:, roll..yaw), and J_U = diag(J21 + J31 + J41 + I_t, J22 + J32 + J42 + I_t, J23)
/// the inertia of U about its mass centre, in which the rotors' axial J33, J43 drop out (a free
/// spin carries no platform rotation about its axis).
/// tests/test_reduced_dynamics.cpp checks it against the Schur complement of computeMassMatrix().
/// \param[out] Vua V_Ua, U's mass-centre velocity coefficients in F2 (attitude columns)
template <typename S>
void computeAttitudeSchurComplement(const ModelTpl<S>& m, const KinematicsTpl<S>& k,
                                    const UpperAssemblyTpl<S>& U, Eigen::Matrix<S, kNa, kNa>& Saa,
                                    Eigen::Matrix<S, 3, kNa>& Vua) {
  using Mat3x5 = Eigen::Matrix<S, 3, kNa>;
  const Mat3x10<S>& W2 = k.Omega[kB2];
  const S e = U.d_com - m.c2();  // C2 -> U's mass centre along u3^(2)
  const Mat3x5 W2a = W2.template middleCols<kNa>(kRoll);
  Vua = k.V[kB2].template middleCols<kNa>(kRoll);
  Vua.row(0) += e * W2a.row(1);  // omega_2 x (e u3) = (e w2, -e w1, 0)
  Vua.row(1) -= e * W2a.row(0);
  Mat3x5 D;  // relative velocity coefficients of C1 and U's mass centre, in F1
  const S mu = m.m1() * U.mass / (m.m1() + U.mass);
  const Vec3<S> JU(m.J21() + m.J31() + m.J41() + U.I_transverse, m.J22() + m.J32() + m.J42() + U.I_transverse,
                   m.J23());
  const Mat3<S>& C = k.C12;
  // The 15 distinct entries (symmetry), at most 9 products each, mirrored.
  const Vec3<S> J1(m.J11(), m.J12(), m.J13());
  const Mat3x10<S>& W1 = k.Omega[kB1];
  for (int j = 0; j < kNa; ++j) {
    D.col(j).noalias() = -(C * Vua.col(j));
    if (j < 3) D.col(j) += k.V[kB1].col(kRoll + j);
  }
  for (int j = 0; j < kNa; ++j)
    for (int i = j; i < kNa; ++i) {
      S t = mu * (D(0, i) * D(0, j) + D(1, i) * D(1, j) + D(2, i) * D(2, j)) +
            JU[0] * W2a(0, i) * W2a(0, j) + JU[1] * W2a(1, i) * W2a(1, j) +
            JU[2] * W2a(2, i) * W2a(2, j);
      if (i < 3)
        t += J1[0] * W1(0, kRoll + i) * W1(0, kRoll + j) + J1[1] * W1(1, kRoll + i) * W1(1, kRoll + j) +
             J1[2] * W1(2, kRoll + i) * W1(2, kRoll + j);
      Saa(i, j) = t;
      Saa(j, i) = t;
    }
}

/// Runs the input checks of forwardDynamics() (q and qd; the model is valid by construction),
/// then kinematics -> loads -> body loads for (q, qd). Throws InvalidInputError on
/// non-finite input, SingularConfigurationError at gimbal lock of the base.
template <typename S>
void prepareReducedDynamics(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ<S>& q,
                            const VecQ<S>& qd) {
  detail::requireFinite(q, "q");
  detail::requireFinite(qd, "qd");
  detail::requireNoGimbalLock(q);
  computeKinematics(model, q, qd, data.kin);
  computeLoads(model, qd, data.kin, data.loads);
  computeBodyLoads(model, data.kin, data.loads, data.f_known, data.n_known);
}

namespace detail {
template <typename S>
const VecQ<S>& reducedDynamicsImpl(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ<S>& q,
                                   const VecQ<S>& qd, const VecTau<S>& Q);
}  // namespace detail

/// Reduced direct dynamics: qdd from M qdd = h + S Q (Kane's form of Eq. 3.86), with the loads
/// the model switches on. Allocation-free.
/// Agrees with forwardDynamicsDense() (the dense LU of the 30x30 augmented system) to rounding;
/// it does not compute R (forwardDynamics(), structured_solve.hpp, adds R to this qdd).
///
/// The solve uses the structure of M: the translations (M_tt = m I) and the rotors
/// (diag(J33, J43)) are eliminated in closed form, the 5x5 attitude Schur complement
/// (computeAttitudeSchurComplement()) is factorised by a fixed-size Cholesky, and the eliminated
/// accelerations follow by back-substitution:
///   a_bar = h_t / m (world frame),  S_aa x_a = h_a - M_ta^T a_bar - w (h_th3 + h_th4),
///   x_t = a_bar - M_ta x_a / m,     x_th = h_th / J_th3 - w . x_a,   w = Omega_2(u3 row, a).
/// Any Eigen arguments bind (expressions such as `q + 0.1 * qd`, blocks, VectorXd of the right
/// size): they are evaluated once; a VecQ / VecTau is taken by reference, without a copy.
/// \param[in] q, qd generalized coordinates and velocities (dim 10 each)
/// \param[in] Q actuation [T1c3, Tc22, T233, T243] (dim 4)
/// \param[in,out] data on return it holds the kinematics, loads and body loads of (q, qd), the
///                Cholesky factor of S_aa and V_Ua (for reducedAffineSplit()), and data.qdd
/// \return data.qdd (dim 10)
/// \throws InvalidInputError on NaN/Inf input; SingularConfigurationError at gimbal lock,
///         when M is not positive definite, or on a non-finite result.
template <typename S, typename Dq, typename Dqd, typename DQ>
const VecQ<S>& reducedDynamics(const ModelTpl<S>& model, DataTpl<S>& data, const Eigen::MatrixBase<Dq>& q,
                               const Eigen::MatrixBase<Dqd>& qd, const Eigen::MatrixBase<DQ>& Q) {
  return detail::withFixedArguments<S>(q, qd, Q, [&](const auto& qv, const auto& qdv, const auto& Qv) -> const VecQ<S>& {
    return detail::reducedDynamicsImpl(model, data, qv, qdv, Qv);
  });
}

namespace detail {
/// reducedDynamics() on fixed-size arguments (one out-of-line definition, instantiated in
/// acuav::compiled).
template <typename S>
const VecQ<S>& reducedDynamicsImpl(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ<S>& q,
                                   const VecQ<S>& qd, const VecTau<S>& Q) {
  using Vec5 = Eigen::Matrix<S, kNa, 1>;
  detail::requireFinite(Q, "Q");
  prepareReducedDynamics(model, data, q, qd);
  const KinematicsTpl<S>& k = data.kin;
  const auto& f = data.f_known;
  const auto& n = data.n_known;
  const UpperAssemblyTpl<S> U = upperAssembly(model);
  const S mt = model.m1() + U.mass;
  if (!(detail::value(model.m1()) > 0.0) || !(detail::value(U.mass) > 0.0) ||
      !(detail::value(model.J33()) > 0.0) || !(detail::value(model.J43()) > 0.0))
    detail::throwNotPositiveDefinite();

  Eigen::Matrix<S, 3, kNa>& Vua = data.Vua;
  computeAttitudeSchurComplement(model, k, U, data.schur, Vua);
  if (!detail::choleskyInPlace(data.schur)) detail::throwNotPositiveDefinite();

  // Translations: h_t = C01 f1 + C02 fU; a_bar = h_t / m resolved in F1 and F2.
  const Vec3<S> fU = f[kB2] + f[kB3] + f[kB4];
  Vec3<S> a_bar;
  a_bar.noalias() = k.C01 * f[kB1];
  a_bar.noalias() += k.C02 * fU;
  a_bar /= mt;
  const Vec3<S> a_bar1 = k.C01.transpose() * a_bar, a_bar2 = k.C02.transpose() * a_bar;
  // Rotor rows: h_th = n_k3 + T.
  const S h3 = n[kB3][2] + Q[kT233], h4 = n[kB4][2] + Q[kT243];
  // Condensed right-hand side. The upper assembly's forces act through its mass centre plus the
  // moment e3 x sum (d_k - d_com) f_k; the rotor rows remove (h3 + h4) along u3^(2).
  Vec3<S> G = (U.d[0] - U.d_com) * f[kB2] + (U.d[1] - U.d_com) * f[kB3] + (U.d[2] - U.d_com) * f[kB4];
  Vec3<S> nU = n[kB2] + n[kB3] + n[kB4];
  nU[0] -= G[1];
  nU[1] += G[0];
  nU[2] -= h3 + h4;
  Vec5 ba;
  ba.noalias() = k.Omega[kB2].template middleCols<kNa>(kRoll).transpose() * nU;
  ba.noalias() += Vua.transpose() * (fU - U.mass * a_bar2);
  const Vec3<S> f1 = f[kB1] - model.m1() * a_bar1;
  ba.template head<3>().noalias() += k.V[kB1].template middleCols<3>(kRoll).transpose() * f1;
  ba.template head<3>().noalias() += k.Omega[kB1].template middleCols<3>(kRoll).transpose() * n[kB1];
  ba[kPhi3 - kRoll] += Q[kT1c3];
  ba[kPhi2 - kRoll] += Q[kTc22];
  detail::choleskySolveInPlace(data.schur, ba);

  VecQ<S>& qdd = data.qdd;
  qdd.template segment<kNa>(kRoll) = ba;
  // x_t = a_bar - (m1 C01 V1a + mU C02 VUa) x_a / m.
  Vec3<S> v1, vu;
  v1.noalias() = k.V[kB1].template middleCols<3>(kRoll) * ba.template head<3>();
  vu.noalias() = Vua * ba;
  qdd.template head<3>().noalias() = a_bar - (model.m1() / mt) * (k.C01 * v1);
  qdd.template head<3>().noalias() -= (U.mass / mt) * (k.C02 * vu);
  const S wx = k.Omega[kB2].template block<1, kNa>(2, kRoll).transpose().dot(ba);
  qdd[kTheta3] = h3 / model.J33() - wx;
  qdd[kTheta4] = h4 / model.J43() - wx;
  detail::requireFiniteResult(qdd, "reducedDynamics");
  return qdd;
}
}  // namespace detail

/// X = M^-1 R for generalized forces R (10 x C, column by column), with the Cholesky factor and
/// V_Ua that reducedDynamics() left in `data` (no new kinematics): the block elimination of
/// reducedDynamics() on a generalized right-hand side r,
///   S_aa x_a = r_a - M_ta^T r_t / m - w (r_th3 + r_th4),   M_ta = m1 C01 V_1a + m_U C02 V_Ua,
///   x_t = (r_t - M_ta x_a) / m,   x_th = r_th / J_th - w . x_a,   w = Omega_2(u3 row, a).
/// tests/test_control_structured.cpp checks M x = r with computeMassMatrix().
/// \pre reducedDynamics(model, data, q, qd, Q) has run (any Q).
template <typename S, int C>
Eigen::Matrix<S, kNq, C> reducedMassSolve(const ModelTpl<S>& model, const DataTpl<S>& data,
                                          const Eigen::Matrix<S, kNq, C>& r) {
  using Vec5 = Eigen::Matrix<S, kNa, 1>;
  const KinematicsTpl<S>& k = data.kin;
  const UpperAssemblyTpl<S> U = upperAssembly(model);
  const S mt = model.m1() + U.mass;
  Eigen::Matrix<S, 3, kNa> Mta;
  Mta.template leftCols<3>().noalias() = k.C01 * (model.m1() * k.V[kB1].template middleCols<3>(kRoll));
  Mta.template rightCols<2>().setZero();
  Mta.noalias() += k.C02 * (U.mass * data.Vua);
  const Vec5 w = k.Omega[kB2].template block<1, kNa>(2, kRoll).transpose();
  Eigen::Matrix<S, kNq, C> x;
  for (int c = 0; c < C; ++c) {
    const Vec3<S> rt = r.template block<3, 1>(0, c);
    Vec5 xa = r.template block<kNa, 1>(kRoll, c);
    xa.noalias() -= Mta.transpose() * (rt / mt);
    xa -= (r(kTheta3, c) + r(kTheta4, c)) * w;
    detail::choleskySolveInPlace(data.schur, xa);
    Vec3<S> xt = rt;
    xt.noalias() -= Mta * xa;
    x.template block<3, 1>(0, c) = xt / mt;
    x.template block<kNa, 1>(kRoll, c) = xa;
    const S wx = w.dot(xa);
    x(kTheta3, c) = r(kTheta3, c) / model.J33() - wx;
    x(kTheta4, c) = r(kTheta4, c) / model.J43() - wx;
  }
  return x;
}

/// G = d qdd / d Q = M^-1 S (10x4), the torque part of the affine split qdd = G(q) Q + h(q, qd),
/// from the factor that reducedDynamics() left in `data`: reducedMassSolve() of the four columns of
/// S (actuationMatrix()), no new kinematics.
/// tests/test_linearize.cpp checks it against affineSplit() (dense LU of Eq. 3.86).
/// \pre reducedDynamics(model, data, q, qd, Q) has just run (any Q).
template <typename S>
Eigen::Matrix<S, kNq, kNQ> reducedActuationMap(const ModelTpl<S>& model, const DataTpl<S>& data) {
  return reducedMassSolve(model, data, actuationMatrix<S>());
}

}  // namespace acuav
