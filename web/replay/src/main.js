// Entry point of the replay page (bundled by build.mjs into one inline script): reads the
// embedded data, builds the scene, the player, the HUD and the controls, and exposes
// window.acuavReplay. Any failure is reported in acuavReplay.errors and shown in the page.

import { attachApi, createApi } from './api.js';
import { installControls } from './controls.js';
import { readReplayData } from './data.js';
import { Hud } from './hud.js';
import { VehicleKinematics } from './kinematics.js';
import { Player } from './player.js';
import { ReplayScene } from './scene.js';

const api = createApi(window);

function start() {
  const data = readReplayData(document);
  const source = document.getElementById('source');
  if (source) source.textContent = `${data.source} · ${data.n} rows · t = ${data.t[0]} … ${data.t[data.n - 1]} s`;
  if (!data.has.reference) document.getElementById('legend-reference').hidden = true;
  const kin = new VehicleKinematics(data.geometry);
  const canvas = document.getElementById('view');
  const scene = new ReplayScene(canvas, data, kin);
  const player = new Player(data, kin, scene);
  const hud = new Hud(document.getElementById('hud-table'), data, scene);
  const refreshControls = installControls(player, scene);
  player.listeners.push((p) => hud.update(p), refreshControls);
  const rendered = attachApi(api, player, scene, kin);

  const fit = () => {
    scene.resize(canvas.clientWidth, canvas.clientHeight);
    player.invalidate();
  };
  fit();
  new ResizeObserver(fit).observe(canvas);

  player.apply();
  scene.resetCamera();
  player.drawNow();
  rendered();
  player.start();
}

try {
  start();
} catch (e) {
  api.reportError(e);
}
