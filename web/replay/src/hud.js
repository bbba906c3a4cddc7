// The heads-up display: t, the position of B, the attitude of B1 (phi1', phi2', phi3'), the tilt
// of B2 (phi2, phi3), the rotor speeds (theta3_dot, theta4_dot) and, with --stewart columns, the
// leg forces. Text nodes are made once; a refresh sets their data (at most every 100 ms while
// playing, see player.js).

const DEG = 180 / Math.PI;

function row(table, label, unit) {
  const tr = table.insertRow();
  const th = document.createElement('th');
  th.textContent = label;
  tr.appendChild(th);
  const td = tr.insertCell();
  const text = document.createTextNode('');
  td.appendChild(text);
  const u = tr.insertCell();
  u.textContent = unit;
  u.className = 'unit';
  return text;
}

/** v to `digits` decimals, without the sign of a value that rounds to zero ("-0.000"). */
function fmt(v, digits) {
  const s = v.toFixed(digits);
  return s.charCodeAt(0) === 45 && Number(s) === 0 ? s.slice(1) : s;
}

export class Hud {
  constructor(table, data, scene) {
    this.data = data;
    this.scene = scene;
    this.t = row(table, 't', 's');
    this.pos = row(table, 'x y z', 'm');
    this.att = row(table, "φ1' φ2' φ3'", '°');
    this.tilt = row(table, 'φ2 φ3', '°');
    this.rotors = data.has.rates ? row(table, 'θ̇3 θ̇4', 'rad/s') : null;
    this.forces = data.has.stewart ? row(table, 'f1 f2 f3', 'N') : null;
    this.view = row(table, 'rotors drawn', '');
    this._rates = data.has.rates ? [data.columns.theta3_dot, data.columns.theta4_dot] : null;
  }

  update(player) {
    const q = player.q;
    this.t.data = `${fmt(player.time, 3)} / ${fmt(player.tEnd, 2)}`;
    this.pos.data = `${fmt(q[0], 3)} ${fmt(q[1], 3)} ${fmt(q[2], 3)}`;
    this.att.data = `${fmt(q[3] * DEG, 2)} ${fmt(q[4] * DEG, 2)} ${fmt(q[5] * DEG, 2)}`;
    this.tilt.data = `${fmt(q[6] * DEG, 2)} ${fmt(q[7] * DEG, 2)}`;
    if (this.rotors) {
      const c = player.cursor;
      this.rotors.data = `${fmt(c.sample(this._rates[0]), 1)} ${fmt(c.sample(this._rates[1]), 1)}`;
    }
    if (this.forces) {
      const f = player.forces;
      this.forces.data = `${fmt(f[0], 2)} ${fmt(f[1], 2)} ${fmt(f[2], 2)}`;
    }
    const s = this.scene.rotorSlowdown;
    this.view.data = s === 1 ? 'at true speed' : `at 1/${Math.round(1 / s)} speed`;
  }
}
