// The trajectory embedded in the page by `acuav replay` (src/cli/cmd_replay.cpp writes it as JSON,
// schema "acuav-replay/1", in <script type="application/json" id="acuav-replay-data">):
//   { schema, title, source, rows, geometry: {b0, d0, l0, ...}, columns: {t: [...], x: [...], ...} }
// Every column has `rows` numbers, as the shortest decimal that reads back to the CSV's double.
// The CLI has validated them (finite, t non-decreasing, the required columns); this module checks
// the shape again so that a hand-edited page fails with a clear message.

import { Q_COLUMNS } from './kinematics.js';

export const DATA_SCHEMA = 'acuav-replay/1';
export const REQUIRED_COLUMNS = Object.freeze(['t', ...Q_COLUMNS]);

function fail(message) {
  throw new Error(`acuav replay data: ${message}`);
}

/** Parses the embedded data into Float64Arrays: {title, source, geometry, n, t, columns, has}. */
export function readReplayData(doc) {
  const el = doc.getElementById('acuav-replay-data');
  if (!el) fail('no element #acuav-replay-data in the page');
  const raw = JSON.parse(el.textContent);
  if (raw.schema !== DATA_SCHEMA) fail(`schema: expected '${DATA_SCHEMA}', got '${raw.schema}'`);
  const n = raw.rows;
  if (!Number.isInteger(n) || n < 1) fail(`rows: expected a positive integer, got ${n}`);
  const columns = Object.create(null);
  for (const name of Object.keys(raw.columns)) {
    const values = raw.columns[name];
    if (!Array.isArray(values) || values.length !== n)
      fail(`column '${name}': expected ${n} numbers, got ${Array.isArray(values) ? values.length : typeof values}`);
    columns[name] = Float64Array.from(values);
  }
  for (const name of REQUIRED_COLUMNS) if (!columns[name]) fail(`missing column '${name}'`);
  const hasAll = (names) => names.every((c) => columns[c] !== undefined);
  return {
    title: String(raw.title ?? ''),
    source: String(raw.source ?? ''),
    geometry: raw.geometry,
    n,
    t: columns.t,
    columns,
    has: {
      reference: hasAll(['x_ref', 'y_ref', 'z_ref']),
      stewart: hasAll(['f1', 'f2', 'f3']),
      rates: hasAll(['theta3_dot', 'theta4_dot']),
    },
  };
}

/** A position in time: the sample index i with t[i] <= time < t[i+1] and the fraction alpha. */
export class TimeCursor {
  constructor(t) {
    this.t = t;
    this.time = t[0];  // set it, then call seek() (no double crosses the call)
    this.i = 0;
    this.alpha = 0;
  }

  /** Moves to this.time (clamped to [t0, t_end]); at a sample time alpha is exactly 0. */
  seek() {
    const t = this.t, last = t.length - 1, time = this.time;
    if (!(time > t[0])) {
      this.i = 0;
      this.alpha = 0;
      return;
    }
    if (time >= t[last]) {
      this.i = last;
      this.alpha = 0;
      return;
    }
    let lo = 0, hi = last;  // t[lo] <= time < t[hi]
    while (hi - lo > 1) {
      const mid = (lo + hi) >>> 1;
      if (t[mid] <= time) lo = mid;
      else hi = mid;
    }
    this.i = lo;
    const span = t[lo + 1] - t[lo];
    this.alpha = span > 0 ? (time - t[lo]) / span : 0;
  }

  /** out[j] = the column `a` at the cursor: linear between samples, the sample itself at a
   *  sample time. Writes into an array rather than returning a double (see kinematics.js). */
  sampleInto(out, j, a) {
    const i = this.i, alpha = this.alpha;
    out[j] = alpha === 0 ? a[i] : a[i] + alpha * (a[i + 1] - a[i]);
  }

  /** The column `a` at the cursor (for the HUD and the API; returns a double). */
  sample(a) {
    const i = this.i, alpha = this.alpha;
    return alpha === 0 ? a[i] : a[i] + alpha * (a[i + 1] - a[i]);
  }
}
