// The controls of the page (markup in template.html): play/pause, speed, the time slider, the
// camera mode (follow the vehicle or orbit the whole path), the rotor slow-down, the layers, and
// the keyboard shortcuts (KEYS, also listed in the page's help box).

import { SPEEDS } from './player.js';

export const ROTOR_SLOWDOWNS = Object.freeze([1, 0.1, 0.01, 0.001]);

export const KEYS = Object.freeze([
  ['Space', 'play / pause'],
  ['← →', 'back / forward 0.1 s (with Shift: 1 s)'],
  [', .', 'one sample back / forward'],
  ['Home End', 'start / end'],
  ['[ ]', 'slower / faster'],
  ['C', 'camera: follow / orbit'],
  ['V', 'reset the view'],
  ['R', 'rotor slow-down: 1, 1/10, 1/100, 1/1000'],
  ['G T P L F', 'grid, trail, reference path, legs, leg forces'],
  ['H', 'show / hide this help'],
]);

const byId = (id) => document.getElementById(id);

export function installControls(player, scene) {
  const play = byId('play'), speed = byId('speed'), slider = byId('time'), camera = byId('camera');
  const rotor = byId('rotor'), help = byId('help');

  for (const s of SPEEDS) speed.add(new Option(`${s}×`, String(s), false, s === player.speed));
  for (const s of ROTOR_SLOWDOWNS)
    rotor.add(new Option(s === 1 ? 'true speed' : `1/${Math.round(1 / s)}`, String(s), false, s === scene.rotorSlowdown));
  slider.min = String(player.t0);
  slider.max = String(player.tEnd);
  slider.step = 'any';

  const keyList = byId('keys');
  for (const [k, what] of KEYS) {
    const dt = document.createElement('dt');
    dt.textContent = k;
    const dd = document.createElement('dd');
    dd.textContent = what;
    keyList.append(dt, dd);
  }

  const layers = {};
  for (const name of ['grid', 'trail', 'reference', 'legs', 'forces']) {
    const box = byId(`layer-${name}`);
    if (!scene.layers[name]) {
      box.parentElement.hidden = true;
      continue;
    }
    layers[name] = box;
    box.checked = scene.layers[name].visible;
    box.addEventListener('change', () => {
      scene.setLayer(name, box.checked);
      player.invalidate();
    });
  }
  const toggleLayer = (name) => {
    const box = layers[name];
    if (!box) return;
    box.checked = !box.checked;
    scene.setLayer(name, box.checked);
    player.invalidate();
  };

  play.addEventListener('click', () => {
    player.toggle();
    play.blur();  // so that Space, handled below, does not press the button a second time
  });
  speed.addEventListener('change', () => player.setSpeed(Number(speed.value)));
  slider.addEventListener('input', () => player.setTime(Number(slider.value)));
  camera.addEventListener('change', () => {
    scene.setCameraMode(camera.value);
    player.invalidate();
  });
  const setRotor = (s) => {
    scene.rotorSlowdown = s;
    rotor.value = String(s);
    player.drawNow();
  };
  rotor.addEventListener('change', () => setRotor(Number(rotor.value)));
  scene.controls.addEventListener('change', () => player.invalidate());

  const stepSpeed = (dir) => {
    const i = SPEEDS.indexOf(player.speed);
    const j = Math.min(SPEEDS.length - 1, Math.max(0, (i < 0 ? 3 : i) + dir));
    player.setSpeed(SPEEDS[j]);
    speed.value = String(SPEEDS[j]);
  };
  const stepSample = (dir) => {
    const c = player.cursor, t = player.data.t;
    const i = dir > 0 ? Math.min(t.length - 1, c.i + 1) : (c.alpha > 0 ? c.i : Math.max(0, c.i - 1));
    player.setTime(t[i]);
  };

  window.addEventListener('keydown', (e) => {
    // A focused menu or text field keeps its own keys.
    if (e.target instanceof HTMLSelectElement) return;
    if (e.target instanceof HTMLInputElement && e.target.type !== 'range' && e.target.type !== 'checkbox') return;
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const big = e.shiftKey ? 1 : 0.1;
    switch (e.key) {
      case ' ': player.toggle(); break;
      case 'ArrowLeft': player.setTime(player.time - big); break;
      case 'ArrowRight': player.setTime(player.time + big); break;
      case ',': stepSample(-1); break;
      case '.': stepSample(1); break;
      case 'Home': player.setTime(player.t0); break;
      case 'End': player.setTime(player.tEnd); break;
      case '[': stepSpeed(-1); break;
      case ']': stepSpeed(1); break;
      case 'c': case 'C':
        camera.value = scene.cameraMode === 'follow' ? 'orbit' : 'follow';
        scene.setCameraMode(camera.value);
        player.invalidate();
        break;
      case 'v': case 'V': scene.resetCamera(); player.invalidate(); break;
      case 'r': case 'R': {
        const i = ROTOR_SLOWDOWNS.indexOf(scene.rotorSlowdown);
        setRotor(ROTOR_SLOWDOWNS[(i + 1) % ROTOR_SLOWDOWNS.length]);
        break;
      }
      case 'g': case 'G': toggleLayer('grid'); break;
      case 't': case 'T': toggleLayer('trail'); break;
      case 'p': case 'P': toggleLayer('reference'); break;
      case 'l': case 'L': toggleLayer('legs'); break;
      case 'f': case 'F': toggleLayer('forces'); break;
      case 'h': case 'H': case '?': help.hidden = !help.hidden; break;
      default: return;
    }
    e.preventDefault();
  });

  // Reflect the state in the controls (called by the player at most every 100 ms while playing).
  return function refreshControls(p) {
    play.textContent = p.playing ? '❚❚' : '▶';
    play.title = p.playing ? 'pause (Space)' : 'play (Space)';
    if (document.activeElement !== slider) slider.value = String(p.time);
    if (Number(rotor.value) !== scene.rotorSlowdown) rotor.value = String(scene.rotorSlowdown);
  };
}
