// The model's kinematics in double precision, for the scene and for window.acuavReplay.pose().
//
// Conventions (include/acuav/math/rotation.hpp, include/acuav/kinematics/influence_coefficients.hpp,
// docs/model.md; quaternions are [x, y, z, w], Hamilton products, active rotations):
//   C01 = Rz(phi3') Ry(phi2') Rx(phi1')                F1 -> F0, RFB-321, Eq. (2.9)
//   C12 = Rz(phi3) Ry(phi2)   (C1c = Rz(phi3), Cc2 = Ry(phi2))   F2 -> F1, Eqs. (2.10), (3.17)
//   C02 = C01 C12, C03 = C02 Rz(theta3), C04 = C02 Rz(theta4)    Eqs. (2.11)-(2.13)
//   B  = (x, y, z)                  origin of F1 (the CSV's position)
//   Q  = B + l0 C01 u3              origin of F2, the universal-joint centre, Eq. (2.61)
//   P1 = Q + h0 C02 u3, P2 = Q + (h0 + h1) C02 u3    the rotor centres, origins of F3 and F4
// Stewart legs (include/acuav/mechanism/stewart.hpp, Chapter 5), in F1 with a_k = 0, +gamma, -gamma:
//   D_k = b0 Rz(a_k) u1,  E_k = l0 u3 + d0 C12 Rz(phi3'' + a_k) u1,  s_k mu_k = E_k - D_k.
//
// update() writes into preallocated Float64Arrays only, and passes no double to a call:
// nothing is allocated per frame.

/** Index of each generalized coordinate in the state array q (Eq. 2.5, include/acuav/state.hpp). */
export const Q_INDEX = Object.freeze({
  x: 0, y: 1, z: 2, phi1p: 3, phi2p: 4, phi3p: 5, phi2: 6, phi3: 7, theta3: 8, theta4: 9,
});
/** The CSV column of each entry of q, in order. */
export const Q_COLUMNS = Object.freeze(['x', 'y', 'z', 'phi1p', 'phi2p', 'phi3p', 'phi2', 'phi3',
  'theta3', 'theta4']);
/** The bodies pose() knows. */
export const BODY_NAMES = Object.freeze(['B1', 'B2', 'B3', 'B4']);

/** out = the rotation by the angle a[i] about coordinate axis `axis` (0, 1, 2). The angle is read
 *  from an array so that no double crosses a call (V8 boxes doubles passed to a call that it
 *  does not inline: one heap allocation each). */
export function quatAxis(out, axis, a, i) {
  const half = 0.5 * a[i];
  const s = Math.sin(half);
  out[0] = axis === 0 ? s : 0;
  out[1] = axis === 1 ? s : 0;
  out[2] = axis === 2 ? s : 0;
  out[3] = Math.cos(half);
  return out;
}

/** out = a b (Hamilton product: rotate by b, then by a). `out` may be `a` or `b`. */
export function quatMul(out, a, b) {
  const ax = a[0], ay = a[1], az = a[2], aw = a[3];
  const bx = b[0], by = b[1], bz = b[2], bw = b[3];
  out[0] = aw * bx + ax * bw + ay * bz - az * by;
  out[1] = aw * by - ax * bz + ay * bw + az * bx;
  out[2] = aw * bz + ax * by - ay * bx + az * bw;
  out[3] = aw * bw - ax * bx - ay * by - az * bz;
  return out;
}

/** out = q v q* (the vector v rotated by the unit quaternion q). `out` may be `v`. */
export function quatRotate(out, q, v) {
  const qx = q[0], qy = q[1], qz = q[2], qw = q[3];
  const vx = v[0], vy = v[1], vz = v[2];
  // t = 2 q_vec x v; v' = v + w t + q_vec x t
  const tx = 2 * (qy * vz - qz * vy), ty = 2 * (qz * vx - qx * vz), tz = 2 * (qx * vy - qy * vx);
  out[0] = vx + qw * tx + (qy * tz - qz * ty);
  out[1] = vy + qw * ty + (qz * tx - qx * tz);
  out[2] = vz + qw * tz + (qx * ty - qy * tx);
  return out;
}

/** Poses of the four bodies and the Stewart legs for one state q (10 coordinates). */
export class VehicleKinematics {
  /** @param {object} g the geometry of the page data (b0 d0 l0 h0 h1 gamma phi3pp, metres, radians) */
  constructor(g) {
    this.g = g;
    this.q01 = new Float64Array(4);  // C01 as a quaternion
    this.q1c = new Float64Array(4);  // C1c = Rz(phi3), the cross-link in F1
    this.qc2 = new Float64Array(4);  // Cc2 = Ry(phi2), B2 on the cross-link
    this.q12 = new Float64Array(4);  // C12
    this.q02 = new Float64Array(4);
    this.q03 = new Float64Array(4);
    this.q04 = new Float64Array(4);
    this.rB = new Float64Array(3);
    this.rQ = new Float64Array(3);
    this.rP1 = new Float64Array(3);
    this.rP2 = new Float64Array(3);
    this.D = [new Float64Array(3), new Float64Array(3), new Float64Array(3)];  // in F1
    this.E = [new Float64Array(3), new Float64Array(3), new Float64Array(3)];  // in F1
    this.mu = [new Float64Array(3), new Float64Array(3), new Float64Array(3)];  // unit, in F1
    this.s = new Float64Array(3);  // leg lengths [m], Eq. (5.39)
    this.mid = [new Float64Array(3), new Float64Array(3), new Float64Array(3)];  // (D_k + E_k) / 2
    this._tmp = new Float64Array(4);
    this._v = new Float64Array(3);
    this._legAngles = new Float64Array([0, g.gamma, -g.gamma]);
    for (let k = 0; k < 3; ++k) {
      const a = this._legAngles[k];
      this.D[k][0] = g.b0 * Math.cos(a);
      this.D[k][1] = g.b0 * Math.sin(a);
      this.D[k][2] = 0;
    }
  }

  /** Computes everything for the state q (Float64Array(10), the order of Q_COLUMNS). */
  update(q) {
    const g = this.g, t = this._tmp, v = this._v;
    // C01 = Rz(phi3') Ry(phi2') Rx(phi1')
    quatAxis(this.q01, 2, q, 5);
    quatMul(this.q01, this.q01, quatAxis(t, 1, q, 4));
    quatMul(this.q01, this.q01, quatAxis(t, 0, q, 3));
    // C12 = C1c Cc2 = Rz(phi3) Ry(phi2)
    quatAxis(this.q1c, 2, q, 7);
    quatAxis(this.qc2, 1, q, 6);
    quatMul(this.q12, this.q1c, this.qc2);
    quatMul(this.q02, this.q01, this.q12);
    quatMul(this.q03, this.q02, quatAxis(t, 2, q, 8));
    quatMul(this.q04, this.q02, quatAxis(t, 2, q, 9));
    this.rB[0] = q[0]; this.rB[1] = q[1]; this.rB[2] = q[2];
    v[0] = 0; v[1] = 0; v[2] = g.l0;
    quatRotate(v, this.q01, v);
    for (let i = 0; i < 3; ++i) this.rQ[i] = this.rB[i] + v[i];
    v[0] = 0; v[1] = 0; v[2] = 1;
    quatRotate(v, this.q02, v);  // u3^(2) in F0
    for (let i = 0; i < 3; ++i) {
      this.rP1[i] = this.rQ[i] + g.h0 * v[i];
      this.rP2[i] = this.rQ[i] + (g.h0 + g.h1) * v[i];
    }
    // The legs in F1: E_k = l0 u3 + d0 Rz(phi3) Ry(phi2) (cos psi, sin psi, 0), psi = phi3'' + a_k.
    const c2 = Math.cos(q[6]), s2 = Math.sin(q[6]), c3 = Math.cos(q[7]), s3 = Math.sin(q[7]);
    for (let k = 0; k < 3; ++k) {
      const psi = g.phi3pp + this._legAngles[k];
      const u = c2 * Math.cos(psi), w = Math.sin(psi), z = -s2 * Math.cos(psi);
      const E = this.E[k], D = this.D[k], mu = this.mu[k];
      E[0] = g.d0 * (c3 * u - s3 * w);
      E[1] = g.d0 * (s3 * u + c3 * w);
      E[2] = g.l0 + g.d0 * z;
      const lx = E[0] - D[0], ly = E[1] - D[1], lz = E[2] - D[2];
      const len = Math.sqrt(lx * lx + ly * ly + lz * lz);
      this.s[k] = len;
      mu[0] = lx / len; mu[1] = ly / len; mu[2] = lz / len;
      const mid = this.mid[k];
      mid[0] = 0.5 * (D[0] + E[0]); mid[1] = 0.5 * (D[1] + E[1]); mid[2] = 0.5 * (D[2] + E[2]);
    }
  }

  /** A new {position, quaternion} of body `name` in F0 (allocates: for the API, not per frame). */
  pose(name) {
    switch (name) {
      case 'B1': return { position: Array.from(this.rB), quaternion: Array.from(this.q01) };
      case 'B2': return { position: Array.from(this.rQ), quaternion: Array.from(this.q02) };
      case 'B3': return { position: Array.from(this.rP1), quaternion: Array.from(this.q03) };
      case 'B4': return { position: Array.from(this.rP2), quaternion: Array.from(this.q04) };
      default:
        throw new RangeError(`pose: unknown body '${name}', expected one of ${BODY_NAMES.join(', ')}`);
    }
  }
}
