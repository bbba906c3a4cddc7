// The three.js scene, drawn to scale from the model parameters (metres, F0 with u3 up):
//   B1: the base plate (radius b0, thickness tp) with its four fins (lf x hf, centres at
//       -(tp + hf)/2 u3 + b0 n_fk, normals n_fk = +-u1, +-u2; Eq. 3.45) and the mast B -> Q;
//   Bc: the cross-link at Q, turned by phi3 about u3^(1);
//   B2: the upper platform (radius d0) tilted by phi2 about u2^(c), the shaft, the two hubs;
//   B3, B4: two-bladed rotors at P1, P2 turned by theta3, theta4 (optionally slowed down);
//   the three Stewart legs D_k -> E_k, and with f1..f3 in the data an arrow per leg whose length
//   is the leg force (on the platform at E_k along +mu_k, Eqs. 5.47-5.52);
//   the path of B as a trail, the reference path (x_ref, y_ref, z_ref) dashed, a ground grid and
//   the axes of F0.
// Every geometry and material is made once in the constructor; update() only sets positions,
// quaternions, scales and draw ranges (no allocation per frame).

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

/** The propeller radius: APC 9x6 (thesis Section 6.1, 9 in diameter); drawn only. */
export const DEFAULT_BLADE_RADIUS = 0.1143;
export const BACKGROUND = 0x1d2128;

const COLORS = {
  b1: 0x8ea4c8, fin: 0x5f7aa8, b2: 0xd7b56d, shaft: 0xb0b0b0, cross: 0xe07a3f, blade3: 0x4fc3a1,
  blade4: 0xe36f8a, tip: 0xffffff, leg: 0xc8c8c8, joint: 0xf0f0f0, trail: 0x59c2ff, ref: 0xffd166,
  push: 0xff5d5d, pull: 0x5dff8a,
};

function mesh(geometry, material, x = 0, y = 0, z = 0) {
  const m = new THREE.Mesh(geometry, material);
  m.position.set(x, y, z);
  return m;
}

/** A cylinder along u3, from z = z0 to z = z1. */
function zCylinder(radius, z0, z1, material, segments = 24) {
  const geo = new THREE.CylinderGeometry(radius, radius, z1 - z0, segments);
  geo.rotateX(Math.PI / 2);
  return mesh(geo, material, 0, 0, 0.5 * (z0 + z1));
}

/** A line through the n points (xs[i], ys[i], zs[i]). */
function lineGeometry(xs, ys, zs, n) {
  const pos = new Float32Array(3 * n);
  for (let i = 0; i < n; ++i) {
    pos[3 * i] = xs[i];
    pos[3 * i + 1] = ys[i];
    pos[3 * i + 2] = zs[i];
  }
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  return geo;
}

export class ReplayScene {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {object} data     readReplayData()
   * @param {object} kin      VehicleKinematics (its arrays are read by update())
   */
  constructor(canvas, data, kin) {
    const g = data.geometry;
    this.data = data;
    this.kin = kin;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(BACKGROUND, 1);
    // Everything is opaque: no need to sort the render lists (three.js sorts into new arrays).
    this.renderer.sortObjects = false;
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404048, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -3, 5);
    this.scene.add(sun);

    this.camera = new THREE.PerspectiveCamera(45, 1, 0.005, 500);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;

    this.layers = {};
    this._buildWorld(data);
    this._buildVehicle(g, data);
    this._tmpA = new THREE.Vector3();
    this._tmpB = new THREE.Vector3();
    this._yAxis = new THREE.Vector3(0, 1, 0);
    this._rotorQ = new Float64Array(4);  // Rz(theta * slow-down), x = y = 0
    this.followTarget = new THREE.Vector3();
    this.cameraMode = 'follow';
    this.rotorSlowdown = 0.01;
  }

  _buildWorld(data) {
    const t = data.columns;
    const n = data.n;
    // Extent of the path for the grid and the orbit view.
    let xmin = Infinity, xmax = -Infinity, ymin = Infinity, ymax = -Infinity, zmax = -Infinity;
    for (let i = 0; i < n; ++i) {
      xmin = Math.min(xmin, t.x[i]); xmax = Math.max(xmax, t.x[i]);
      ymin = Math.min(ymin, t.y[i]); ymax = Math.max(ymax, t.y[i]);
      zmax = Math.max(zmax, t.z[i]);
    }
    this.pathCentre = new THREE.Vector3(0.5 * (xmin + xmax), 0.5 * (ymin + ymax), 0.5 * Math.max(zmax, 0));
    this.pathRadius = Math.max(0.5, 0.5 * Math.hypot(xmax - xmin, ymax - ymin, zmax));
    const half = Math.max(2, Math.ceil(Math.max(Math.abs(xmin), Math.abs(xmax), Math.abs(ymin), Math.abs(ymax)) + 1));
    const grid = new THREE.GridHelper(2 * half, 8 * half, 0x59606e, 0x353b46);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; F0's ground is x-y
    this.scene.add(grid);
    this.layers.grid = grid;
    const axes = new THREE.AxesHelper(0.3);  // u1 red, u2 green, u3 blue
    this.scene.add(axes);
    this.layers.axes = axes;

    const trailGeo = lineGeometry(t.x, t.y, t.z, n);
    trailGeo.setDrawRange(0, 1);
    this.trail = new THREE.Line(trailGeo, new THREE.LineBasicMaterial({ color: COLORS.trail }));
    this.trail.frustumCulled = false;
    this.scene.add(this.trail);
    this.layers.trail = this.trail;

    if (data.has.reference) {
      const ref = new THREE.Line(lineGeometry(t.x_ref, t.y_ref, t.z_ref, n), new THREE.LineDashedMaterial({
        color: COLORS.ref, dashSize: 0.05, gapSize: 0.03,
      }));
      ref.computeLineDistances();
      ref.frustumCulled = false;
      this.scene.add(ref);
      this.layers.reference = ref;
    }
  }

  _buildVehicle(g, data) {
    const R = g.blade_radius || DEFAULT_BLADE_RADIUS;
    const mat = (color) => new THREE.MeshLambertMaterial({ color });
    const m = {
      b1: mat(COLORS.b1), fin: mat(COLORS.fin), b2: mat(COLORS.b2), shaft: mat(COLORS.shaft),
      cross: mat(COLORS.cross), blade3: mat(COLORS.blade3), blade4: mat(COLORS.blade4),
      tip: mat(COLORS.tip), leg: mat(COLORS.leg), joint: mat(COLORS.joint),
    };
    const vehicle = new THREE.Group();
    this.scene.add(vehicle);
    this.layers.vehicle = vehicle;

    // B1 in F1 (origin B).
    const b1 = new THREE.Group();
    vehicle.add(b1);
    b1.add(zCylinder(g.b0, -0.5 * g.tp, 0.5 * g.tp, m.b1, 48));
    const finThickness = Math.max(0.0015, 0.3 * g.tp);
    const finGeo = new THREE.BoxGeometry(finThickness, g.lf, g.hf);  // normal along u1
    for (let k = 0; k < 4; ++k) {
      const a = 0.5 * Math.PI * k;
      const fin = mesh(finGeo, m.fin, g.b0 * Math.cos(a), g.b0 * Math.sin(a), -0.5 * (g.tp + g.hf));
      fin.rotation.z = a;
      b1.add(fin);
    }
    b1.add(zCylinder(1.5 * g.r_shaft, 0.5 * g.tp, g.l0, m.shaft));  // mast B -> Q
    const jointGeo = new THREE.SphereGeometry(Math.max(0.004, 0.6 * g.tp), 12, 8);
    for (let k = 0; k < 3; ++k) {
      const D = this.kin.D[k];
      b1.add(mesh(jointGeo, m.joint, D[0], D[1], D[2]));
    }

    // The cross-link Bc at Q: the pin of the first joint (u3^(1)) and the bar of the second (u2^(c)).
    const bc = new THREE.Group();
    bc.position.set(0, 0, g.l0);
    b1.add(bc);
    const pinLen = Math.max(0.03, 0.4 * g.d0);
    bc.add(mesh(new THREE.BoxGeometry(0.006, pinLen, 0.006), m.cross));
    bc.add(zCylinder(0.004, -0.012, 0.004, m.cross, 12));

    // B2 in F2 (origin Q).
    const b2 = new THREE.Group();
    bc.add(b2);
    b2.add(zCylinder(g.d0, -0.5 * g.tp, 0.5 * g.tp, m.b2, 48));
    for (let k = 0; k < 3; ++k) {
      const psi = g.phi3pp + [0, g.gamma, -g.gamma][k];
      b2.add(mesh(jointGeo, m.joint, g.d0 * Math.cos(psi), g.d0 * Math.sin(psi), 0));
    }
    b2.add(zCylinder(g.r_shaft, 0.5 * g.tp, g.h0 + g.h1 + 0.5 * g.h_hub, m.shaft, 12));
    const hubR = Math.max(3 * g.r_shaft, 0.008);
    const rotor = (z, bladeMat) => {
      const hub = zCylinder(hubR, z - 0.5 * g.h_hub, z + 0.5 * g.h_hub, m.shaft);
      b2.add(hub);
      const r = new THREE.Group();
      r.position.set(0, 0, z);
      const bladeGeo = new THREE.BoxGeometry(R - hubR, 0.022, 0.003);
      r.add(mesh(bladeGeo, bladeMat, 0.5 * (R + hubR), 0, 0));
      r.add(mesh(bladeGeo, bladeMat, -0.5 * (R + hubR), 0, 0));
      r.add(mesh(new THREE.BoxGeometry(0.02, 0.023, 0.0035), m.tip, R - 0.01, 0, 0));  // marks blade 1
      b2.add(r);
      return r;
    };
    this.r3 = rotor(g.h0, m.blade3);
    this.r4 = rotor(g.h0 + g.h1, m.blade4);

    // Stewart legs (in F1): unit cylinders along y, placed and stretched per frame.
    const legGeo = new THREE.CylinderGeometry(0.0025, 0.0025, 1, 10);
    this.legs = [];
    const legs = new THREE.Group();
    b1.add(legs);
    for (let k = 0; k < 3; ++k) {
      const leg = mesh(legGeo, m.leg);
      legs.add(leg);
      this.legs.push(leg);
    }
    this.layers.legs = legs;

    // Leg-force arrows: length |f_k| * forceScale along sign(f_k) mu_k at E_k.
    this.arrows = [];
    if (data.has.stewart) {
      let fmax = 0;
      for (const c of ['f1', 'f2', 'f3']) {
        const f = data.columns[c];
        for (let i = 0; i < data.n; ++i) fmax = Math.max(fmax, Math.abs(f[i]));
      }
      this.forceScale = fmax > 0 ? 0.08 / fmax : 0;  // the largest force of the run: 8 cm
      const forces = new THREE.Group();
      b1.add(forces);
      for (let k = 0; k < 3; ++k) {
        const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.05, COLORS.push, 0.012, 0.008);
        forces.add(arrow);
        this.arrows.push(arrow);
      }
      this.layers.forces = forces;
      this._pushColor = new THREE.Color(COLORS.push);
      this._pullColor = new THREE.Color(COLORS.pull);
    }
    this.b1 = b1;
    this.bc = bc;
    this.b2 = b2;
    this.vehicle = vehicle;
  }

  /** The canvas size changed. */
  resize(width, height) {
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / Math.max(1, height);
    this.camera.updateProjectionMatrix();
  }

  /** Puts the camera at a default view of the vehicle (follow) or of the whole path (orbit). */
  resetCamera() {
    const kin = this.kin;
    if (this.cameraMode === 'follow') {
      this.followTarget.set(kin.rQ[0], kin.rQ[1], kin.rQ[2]);
      this.controls.target.copy(this.followTarget);
      this.camera.position.set(kin.rQ[0] + 0.55, kin.rQ[1] - 0.75, kin.rQ[2] + 0.35);
    } else {
      const c = this.pathCentre, r = this.pathRadius;
      this.controls.target.copy(c);
      this.camera.position.set(c.x + 1.6 * r + 0.5, c.y - 2.2 * r - 0.7, c.z + 1.4 * r + 0.5);
    }
    this.controls.update();
  }

  setCameraMode(mode) {
    if (mode !== 'follow' && mode !== 'orbit')
      throw new RangeError(`camera mode: expected 'follow' or 'orbit', got '${mode}'`);
    this.cameraMode = mode;
    this.resetCamera();
  }

  setLayer(name, visible) {
    const layer = this.layers[name];
    if (!layer) throw new RangeError(`layer: unknown '${name}', expected one of ${Object.keys(this.layers).join(', ')}`);
    layer.visible = Boolean(visible);
  }

  /**
   * Moves everything to the current state: kin has been updated, q is the state, cursor the
   * TimeCursor (for the trail), forces the leg forces f1..f3 (or null). Allocation-free.
   */
  update(q, cursor, forces) {
    // Only fromArray() and field stores: no double is passed to a call (see kinematics.js).
    const kin = this.kin;
    this.b1.position.fromArray(kin.rB);
    this.b1.quaternion.fromArray(kin.q01);
    this.bc.quaternion.fromArray(kin.q1c);  // C1c = Rz(phi3)
    this.b2.quaternion.fromArray(kin.qc2);  // Cc2 = Ry(phi2)
    const rq = this._rotorQ;
    let h = 0.5 * q[8] * this.rotorSlowdown;
    rq[2] = Math.sin(h); rq[3] = Math.cos(h);
    this.r3.quaternion.fromArray(rq);
    h = 0.5 * q[9] * this.rotorSlowdown;
    rq[2] = Math.sin(h); rq[3] = Math.cos(h);
    this.r4.quaternion.fromArray(rq);
    for (let k = 0; k < 3; ++k) {
      const leg = this.legs[k];
      leg.position.fromArray(kin.mid[k]);
      leg.quaternion.setFromUnitVectors(this._yAxis, this._tmpA.fromArray(kin.mu[k]));
      leg.scale.y = kin.s[k];
    }
    if (forces) {
      for (let k = 0; k < 3; ++k) {
        const arrow = this.arrows[k];
        const push = forces[k] >= 0;
        this._tmpA.fromArray(kin.mu[k]);
        if (!push) this._tmpA.negate();
        arrow.position.fromArray(kin.E[k]);
        arrow.quaternion.setFromUnitVectors(this._yAxis, this._tmpA);  // = setDirection()
        // ArrowHelper.setLength(len, head, width) without passing doubles: its body, inline.
        const len = Math.abs(forces[k]) * this.forceScale;
        arrow.visible = len > 1e-4;
        const head = Math.min(0.012, 0.4 * len), width = Math.min(0.008, 0.3 * len);
        arrow.line.scale.y = Math.max(0.0001, len - head);
        arrow.line.updateMatrix();
        arrow.cone.scale.x = width;
        arrow.cone.scale.y = head;
        arrow.cone.scale.z = width;
        arrow.cone.position.y = len;
        arrow.cone.updateMatrix();
        arrow.setColor(push ? this._pushColor : this._pullColor);
      }
    }
    this.trail.geometry.setDrawRange(0, cursor.i + 1);
    if (this.cameraMode === 'follow') {
      // Keep the camera's offset from Q: move the camera and the orbit target by the same step
      // (the view direction is unchanged, so controls.update(), which allocates an array when it
      // dispatches 'change', is not needed).
      this._tmpB.fromArray(kin.rQ).sub(this.followTarget);
      this.camera.position.add(this._tmpB);
      this.controls.target.add(this._tmpB);
      this.followTarget.fromArray(kin.rQ);
    }
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }

  /** What the renderer holds (geometries, textures, programs): constant once the page runs. */
  stats() {
    const info = this.renderer.info;
    return {
      geometries: info.memory.geometries, textures: info.memory.textures,
      programs: info.programs ? info.programs.length : 0, calls: info.render.calls,
      frame: info.render.frame,
    };
  }
}
