// Playback: the current time, play/pause, speed, and the render loop (requestAnimationFrame).
// A frame interpolates the state at the current time into one preallocated Float64Array,
// updates the kinematics and the scene in place and renders; nothing is allocated per frame
// except the HUD text, which is refreshed at most every HUD_INTERVAL_MS.

import { TimeCursor } from './data.js';
import { Q_COLUMNS } from './kinematics.js';

export const SPEEDS = Object.freeze([0.1, 0.25, 0.5, 1, 2, 4]);
export const HUD_INTERVAL_MS = 100;

export class Player {
  constructor(data, kin, scene) {
    this.data = data;
    this.kin = kin;
    this.scene = scene;
    this.cursor = new TimeCursor(data.t);
    this.t0 = data.t[0];
    this.tEnd = data.t[data.n - 1];
    this.time = this.t0;
    this.speed = 1;
    this.playing = false;
    this.loop = false;
    this.q = new Float64Array(10);
    this.forces = data.has.stewart ? new Float64Array(3) : null;
    this._qCols = Q_COLUMNS.map((c) => data.columns[c]);
    this._fCols = data.has.stewart ? ['f1', 'f2', 'f3'].map((c) => data.columns[c]) : null;
    this._dirty = true;
    this._last = -1;
    this._lastHud = -Infinity;
    this.listeners = [];  // called with (player) after a frame that changed something (HUD)
    this.frames = 0;      // frames rendered
    this._now = 0;  // the clock of the frame [ms]; a field, so that no double crosses a call
    this._frame = (now) => {
      requestAnimationFrame(this._frame);
      this._now = now;
      this.step();
    };
  }

  /** Interpolates the state at this.time and moves the scene there (no rendering). */
  apply() {
    const c = this.cursor;
    c.time = this.time;
    c.seek();
    const q = this.q, cols = this._qCols;
    for (let j = 0; j < 10; ++j) c.sampleInto(q, j, cols[j]);
    if (this.forces) for (let k = 0; k < 3; ++k) c.sampleInto(this.forces, k, this._fCols[k]);
    this.kin.update(q);
    this.scene.update(q, c, this.forces);
  }

  /** Sets the time (clamped to [t0, t_end]) and draws it at once. */
  setTime(t) {
    if (typeof t !== 'number' || !Number.isFinite(t))
      throw new TypeError(`setTime: expected a finite number of seconds, got ${t}`);
    this.time = Math.min(Math.max(t, this.t0), this.tEnd);
    this.drawNow();
  }

  /** Applies and renders synchronously (used by setTime and the controls). */
  drawNow() {
    this.apply();
    this.scene.render();
    this.frames++;
    this._dirty = false;
    this._notify(true);
  }

  play() {
    if (this.time >= this.tEnd) this.time = this.t0;
    this.playing = true;
    this._notify(true);
  }

  pause() {
    this.playing = false;
    this._notify(true);
  }

  toggle() {
    if (this.playing) this.pause();
    else this.play();
  }

  setSpeed(s) {
    if (typeof s !== 'number' || !(s > 0) || !Number.isFinite(s))
      throw new RangeError(`speed: expected a positive number, got ${s}`);
    this.speed = s;
    this._notify(true);
  }

  /** Asks for a redraw at the next animation frame (camera moved, layer toggled, ...). */
  invalidate() {
    this._dirty = true;
  }

  start() {
    requestAnimationFrame(this._frame);
  }

  /** Calls the listeners (HUD, controls) if forced or HUD_INTERVAL_MS after the last call. */
  _notify(force) {
    if (!force && this._now - this._lastHud < HUD_INTERVAL_MS) return;
    this._lastHud = this._now;
    for (let i = 0; i < this.listeners.length; ++i) this.listeners[i](this);
  }

  /** One frame of the loop at the clock this._now [ms]: advance if playing, redraw if needed. */
  step() {
    const now = this._now;
    const dt = this._last < 0 ? 0 : Math.min(0.25, (now - this._last) / 1000);
    this._last = now;
    if (this.playing) {
      this.time += dt * this.speed;
      if (this.time >= this.tEnd) {
        if (this.loop) this.time = this.t0;
        else {
          this.time = this.tEnd;
          this.playing = false;
        }
      }
      this._dirty = true;
    }
    if (!this._dirty) return;
    this._dirty = false;
    this.apply();
    this.scene.render();
    this.frames++;
    this._notify(!this.playing);
  }
}
