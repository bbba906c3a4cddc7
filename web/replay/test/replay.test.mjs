// Browser tests of the `acuav replay` page, in headless Debian chromium driven by puppeteer-core
// (node --test). Run by scripts/test_browser.sh, which writes the CSVs and pages first:
//   ACUAV_REPLAY_TEST_DIR  the folder with <case>.csv and <case>.html (CASES below)
//   ACUAV_NODE_MODULES     where npm ci put puppeteer-core (default: ../node_modules)
//   ACUAV_CHROMIUM         the browser (default /usr/bin/chromium)
// Screenshots are kept as artefacts in $ACUAV_REPLAY_TEST_DIR/screenshots/.
//
// References, all computed here from the CSV text, independently of the page's code:
//  - the attitude of B1 is C01 = Rz(phi3') Ry(phi2') Rx(phi1') (Eq. 2.9, math/rotation.hpp) as
//    3x3 matrices; the page's quaternion is turned into a matrix and compared elementwise (which
//    also makes the test blind to the sign of the quaternion);
//  - B2: C02 = C01 Rz(phi3) Ry(phi2) (Eqs. 2.10, 2.13) at Q = B + l0 C01 u3 (Eq. 2.61);
//    B3, B4: C02 Rz(theta3), C02 Rz(theta4) at P1 = Q + h0 C02 u3, P2 = Q + (h0 + h1) C02 u3;
//    l0 = 0.12 m, h0 = h1 = 0.11 m from Table 6.1 (the tests' parameter file changes phi3pp only).

import assert from 'node:assert/strict';
import { mkdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const dir = process.env.ACUAV_REPLAY_TEST_DIR;
if (!dir) throw new Error('set ACUAV_REPLAY_TEST_DIR (scripts/test_browser.sh does)');
const modules = process.env.ACUAV_NODE_MODULES || path.join(here, '..', 'node_modules');
const puppeteer = createRequire(path.join(modules, 'noop.js'))('puppeteer-core');
const shots = path.join(dir, 'screenshots');
mkdirSync(shots, { recursive: true });

/** The pages scripts/test_browser.sh writes: every kind of CSV `acuav simulate` writes. */
const CASES = {
  hover: 'open loop, hover trim',
  open_loop_reactions: 'open loop with --reactions',
  hover_stewart: 'open loop with --reactions --stewart (phi3pp = pi/3)',
  free_event: 'open loop ended by an event (last row off the output grid)',
  mission: 'closed loop, 15 s at dt 0.01',
  mission_stewart: 'closed loop with --reactions --stewart (phi3pp = pi/3)',
};
const TABLE_6_1 = { l0: 0.12, h0: 0.11, h1: 0.11 };
const POSE_TOL = 1e-9;            // the required bound; the page keeps every double exactly
const READY_MS = 2000;            // target: page ready within 2 s
const PAGE_BYTES = 2 * 1024 * 1024;  // target: the 15 s mission page within 2 MB
const BACKGROUND = [0x1d, 0x21, 0x28];  // scene.js BACKGROUND

// ---- the reference, from the CSV -----------------------------------------------------------
function readCsv(file) {
  const lines = readFileSync(file, 'utf8').trim().split('\n');
  const header = lines[0].split(',');
  const rows = lines.slice(1).map((l) => l.split(',').map(Number));
  const col = (name) => {
    const j = header.indexOf(name);
    assert.ok(j >= 0, `${file}: no column ${name}`);
    return rows.map((r) => r[j]);
  };
  return { header, rows, col, n: rows.length };
}
const Rx = (a) => [[1, 0, 0], [0, Math.cos(a), -Math.sin(a)], [0, Math.sin(a), Math.cos(a)]];
const Ry = (a) => [[Math.cos(a), 0, Math.sin(a)], [0, 1, 0], [-Math.sin(a), 0, Math.cos(a)]];
const Rz = (a) => [[Math.cos(a), -Math.sin(a), 0], [Math.sin(a), Math.cos(a), 0], [0, 0, 1]];
const mul = (A, B) => A.map((r, i) => B[0].map((_, j) => r.reduce((s, _v, k) => s + A[i][k] * B[k][j], 0)));
const col3 = (A) => [A[0][2], A[1][2], A[2][2]];
const axpy = (p, a, v) => p.map((x, i) => x + a * v[i]);
function quatToMatrix([x, y, z, w]) {
  return [
    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
  ];
}
function referencePoses(csv, i) {
  const v = (name) => csv.col(name)[i];
  const C01 = mul(mul(Rz(v('phi3p')), Ry(v('phi2p'))), Rx(v('phi1p')));
  const C02 = mul(C01, mul(Rz(v('phi3')), Ry(v('phi2'))));
  const B = [v('x'), v('y'), v('z')];
  const Q = axpy(B, TABLE_6_1.l0, col3(C01));
  return {
    B1: { R: C01, p: B },
    B2: { R: C02, p: Q },
    B3: { R: mul(C02, Rz(v('theta3'))), p: axpy(Q, TABLE_6_1.h0, col3(C02)) },
    B4: { R: mul(C02, Rz(v('theta4'))), p: axpy(Q, TABLE_6_1.h0 + TABLE_6_1.h1, col3(C02)) },
  };
}
function maxPoseError(pose, ref) {
  const qn = Math.hypot(...pose.quaternion);
  const M = quatToMatrix(pose.quaternion);
  let e = Math.abs(qn - 1);
  for (let r = 0; r < 3; ++r) {
    e = Math.max(e, Math.abs(pose.position[r] - ref.p[r]));
    for (let c = 0; c < 3; ++c) e = Math.max(e, Math.abs(M[r][c] - ref.R[r][c]));
  }
  return e;
}

// ---- the browser -----------------------------------------------------------------------------
let browser;
before(async () => {
  browser = await puppeteer.launch({
    executablePath: process.env.ACUAV_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--no-first-run', '--disable-quic', '--disable-gpu-driver-bug-workarounds'],
  });
});
after(async () => {
  if (browser) await browser.close();
});

/** Opens a page; records console errors, page errors and every request. */
async function open(name) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 720 });
  const problems = [], requests = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console.error: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()}`));
  page.on('request', (r) => requests.push(r.url()));
  const url = pathToFileURL(path.join(dir, `${name}.html`)).href;
  const start = Date.now();
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction('window.acuavReplay && (window.acuavReplay.ready || window.acuavReplay.errors.length > 0)',
    { timeout: 20000 });
  const wallMs = Date.now() - start;
  return { page, problems, requests, url, wallMs };
}

/** Pixels of a PNG screenshot in the central box that differ from the background. */
async function centralForeground(png) {
  const page = await browser.newPage();
  try {
    return await page.evaluate(async (b64, bg) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = new OffscreenCanvas(img.width, img.height);
      const ctx = c.getContext('2d');
      ctx.drawImage(img, 0, 0);
      const w = Math.round(img.width * 0.3), h = Math.round(img.height * 0.4);
      const d = ctx.getImageData(Math.round((img.width - w) / 2), Math.round((img.height - h) / 2), w, h).data;
      let fg = 0;
      for (let i = 0; i < d.length; i += 4)
        if (Math.abs(d[i] - bg[0]) > 12 || Math.abs(d[i + 1] - bg[1]) > 12 || Math.abs(d[i + 2] - bg[2]) > 12) ++fg;
      return fg / (w * h);
    }, Buffer.from(png).toString('base64'), BACKGROUND);
  } finally {
    await page.close();
  }
}

const measured = {};

for (const [name, what] of Object.entries(CASES)) {
  describe(`${name} (${what})`, () => {
    let s, csv;
    before(async () => {
      csv = readCsv(path.join(dir, `${name}.csv`));
      s = await open(name);
    });
    after(async () => {
      if (s) await s.page.close();
    });

    test('loads from file:// with no console errors, no errors, no network, ready within 2 s', async () => {
      assert.deepEqual(s.problems, []);
      assert.deepEqual(await s.page.evaluate(() => acuavReplay.errors), []);
      assert.deepEqual(s.requests, [s.url], 'the page requested something besides itself');
      const info = await s.page.evaluate(() => ({
        ready: acuavReplay.ready, readyMs: acuavReplay.readyMs, n: acuavReplay.frameCount, d: acuavReplay.duration,
      }));
      assert.equal(info.ready, true);
      measured[name] = { readyMs: Math.round(info.readyMs), wallMs: s.wallMs };
      assert.ok(info.readyMs <= READY_MS, `ready after ${info.readyMs} ms (target ${READY_MS})`);
      assert.equal(info.n, csv.n);
      const t = csv.col('t');
      assert.equal(info.d, t[csv.n - 1] - t[0]);
    });

    test('pose(B1..B4) at 20 times equals the CSV state through the model kinematics to 1e-9', async () => {
      const t = csv.col('t');
      let worst = 0;
      for (let k = 0; k < 20; ++k) {
        const i = Math.round((k * (csv.n - 1)) / 19);
        const poses = await s.page.evaluate((ti) => {
          acuavReplay.setTime(ti);
          return ['B1', 'B2', 'B3', 'B4'].map((b) => acuavReplay.pose(b));
        }, t[i]);
        const ref = referencePoses(csv, i);
        ['B1', 'B2', 'B3', 'B4'].forEach((b, j) => {
          const e = maxPoseError(poses[j], ref[b]);
          worst = Math.max(worst, e);
          assert.ok(e <= POSE_TOL, `${b} at t = ${t[i]} (row ${i + 1}): error ${e}`);
        });
        // B1's position is the CSV's x, y, z exactly (the data keep every double).
        assert.deepEqual(poses[0].position, [csv.col('x')[i], csv.col('y')[i], csv.col('z')[i]]);
      }
      measured[name].worstPoseError = worst;
    });

    test('between two rows the state is interpolated linearly (position of B at the midpoint)', async () => {
      const t = csv.col('t'), i = Math.floor(csv.n / 2) - 1;
      const p = await s.page.evaluate((tm) => {
        acuavReplay.setTime(tm);
        return acuavReplay.pose('B1').position;
      }, 0.5 * (t[i] + t[i + 1]));
      for (const [k, c] of ['x', 'y', 'z'].entries()) {
        const v = csv.col(c);
        assert.ok(Math.abs(p[k] - 0.5 * (v[i] + v[i + 1])) <= 1e-12, `${c}: ${p[k]}`);
      }
    });

    test('leg-force arrows exactly when the CSV has f1..f3', async () => {
      const tryLayer = (layer) => s.page.evaluate((l) => {
        try {
          acuavReplay.setLayer(l, true);
          return 'ok';
        } catch (e) {
          return e.message;
        }
      }, layer);
      for (const [layer, column] of [['forces', 'f1'], ['reference', 'x_ref']]) {
        const r = await tryLayer(layer);
        if (csv.header.includes(column)) assert.equal(r, 'ok');
        else assert.match(r, new RegExp(`unknown '${layer}'`));
      }
    });
  });
}

describe('screenshots show the vehicle', () => {
  for (const [name, t] of [['hover', 5], ['mission', 8], ['mission_stewart', 8]]) {
    test(`${name} at t = ${t} s: the middle of the image is the vehicle`, async () => {
      const s = await open(name);
      try {
        await s.page.evaluate((tt) => acuavReplay.setTime(tt), t);
        const png = await s.page.screenshot({ path: path.join(shots, `${name}_t${t}.png`) });
        const withVehicle = await centralForeground(png);
        await s.page.evaluate(() => acuavReplay.setLayer('vehicle', false));
        const pngWithout = await s.page.screenshot({ path: path.join(shots, `${name}_t${t}_no_vehicle.png`) });
        const without = await centralForeground(pngWithout);
        measured[`screenshot_${name}`] = { withVehicle, without };
        assert.ok(withVehicle >= 0.05, `only ${(100 * withVehicle).toFixed(1)} % of the middle is not background`);
        assert.ok(withVehicle - without >= 0.04,
          `hiding the vehicle changes only ${(100 * (withVehicle - without)).toFixed(1)} % of the middle`);
        assert.deepEqual(s.problems, []);
      } finally {
        await s.page.close();
      }
    });
  }
});

describe('controls', () => {
  test('keys and buttons drive the player: Home End , . Space [ ] C, the play button, the slider', async () => {
    const s = await open('mission');
    const csv = readCsv(path.join(dir, 'mission.csv'));
    const t = csv.col('t');
    try {
      const state = () => s.page.evaluate(() => ({
        time: acuavReplay.time, playing: acuavReplay.playing, speed: acuavReplay.speed, camera: acuavReplay.cameraMode,
      }));
      await s.page.focus('#view');
      await s.page.keyboard.press('End');
      assert.equal((await state()).time, t[csv.n - 1]);
      await s.page.keyboard.press('Home');
      assert.equal((await state()).time, t[0]);
      await s.page.keyboard.press('.');
      await s.page.keyboard.press('.');
      await s.page.keyboard.press(',');
      assert.equal((await state()).time, t[1]);
      await s.page.keyboard.press(']');
      assert.equal((await state()).speed, 2);
      await s.page.keyboard.press('[');
      await s.page.keyboard.press('[');
      assert.equal((await state()).speed, 0.5);
      await s.page.keyboard.press('c');
      assert.equal((await state()).camera, 'orbit');
      await s.page.keyboard.press('C');
      assert.equal((await state()).camera, 'follow');
      await s.page.keyboard.press('Space');
      assert.equal((await state()).playing, true);
      await s.page.waitForFunction((t1) => acuavReplay.time > t1, { timeout: 5000 }, t[1]);  // it moves
      await s.page.keyboard.press('Space');
      assert.equal((await state()).playing, false);
      await s.page.click('#play');
      assert.equal((await state()).playing, true);
      await s.page.click('#play');
      assert.equal((await state()).playing, false);
      await s.page.$eval('#time', (el) => {
        el.value = '7.5';
        el.dispatchEvent(new Event('input'));
      });
      assert.equal((await state()).time, 7.5);
      assert.deepEqual(s.problems, []);
      assert.deepEqual(await s.page.evaluate(() => acuavReplay.errors), []);
    } finally {
      await s.page.close();
    }
  });
});

describe('targets', () => {
  test('the 15 s mission page (dt 0.01) is at most 2 MB', () => {
    const bytes = statSync(path.join(dir, 'mission.html')).size;
    measured.missionPageBytes = bytes;
    assert.ok(bytes <= PAGE_BYTES, `${bytes} bytes`);
  });

  test('the render loop keeps its geometries and the scene update allocates nothing per frame', async () => {
    const s = await open('mission_stewart');
    try {
      const cdp = await s.page.createCDPSession();
      await cdp.send('HeapProfiler.enable');
      // Bytes that V8 allocates inside acuavReplay.runFrames (the frames measured), from the
      // sampling heap profiler (one sample per `interval` bytes on average, collected objects too).
      const sample = async (mode, n, interval) => {
        await s.page.evaluate((m, k) => acuavReplay.runFrames(k, 60, m), mode, n);  // warm up
        await cdp.send('HeapProfiler.startSampling', {
          samplingInterval: interval, includeObjectsCollectedByMajorGC: true, includeObjectsCollectedByMinorGC: true,
        });
        const ms = await s.page.evaluate((m, k) => acuavReplay.runFrames(k, 60, m), mode, n);
        const { profile } = await cdp.send('HeapProfiler.stopSampling');
        let bytes = 0;
        const walk = (node, inside) => {
          const here = inside || node.callFrame.functionName === 'runFrames';
          if (here) bytes += node.selfSize;
          node.children.forEach((c) => walk(c, here));
        };
        walk(profile.head, false);
        return { msPerFrame: ms / n, bytesPerFrame: bytes / n };
      };
      // Play the whole run once (30 frames at 2 fps), so that every layer has been drawn (the
      // arrows appear once the legs carry a load).
      await s.page.evaluate(() => acuavReplay.runFrames(30, 2, 'play'));
      const before = await s.page.evaluate(() => acuavReplay.stats());
      const update = await sample('update', 10000, 16);
      const play = await sample('play', 120, 512);
      const render = await sample('render', 120, 512);
      const afterStats = await s.page.evaluate(() => acuavReplay.stats());
      measured.renderLoop = { update, play, render, before, after: afterStats };
      for (const k of ['geometries', 'textures', 'programs'])
        assert.equal(afterStats[k], before[k], `${k}: ${before[k]} before, ${afterStats[k]} after 10480 frames`);
      // The state, kinematics and scene update (our code; 'render' is three.js's renderer):
      // below one 16-byte V8 number box per frame on average, i.e. no objects.
      assert.ok(update.bytesPerFrame < 16, `scene update: ${update.bytesPerFrame} bytes per frame`);
      assert.deepEqual(s.problems, []);
    } finally {
      await s.page.close();
    }
  });
});

after(() => {
  writeFileSync(path.join(dir, 'measurements.json'), `${JSON.stringify(measured, null, 2)}\n`);
  console.log(`acuav replay browser tests: measurements ${JSON.stringify(measured)}`);
});
