// window.acuavReplay: the page's API for tests and users (docs/replay.md).
//   ready        true once the first frame is drawn
//   errors       [] when all is well; every uncaught error and failed start adds a message
//   duration     t_end - t0 [s];  frameCount  the number of CSV rows;  t0, tEnd  [s]
//   setTime(t)   draws the state at CSV time t (clamped to [t0, tEnd]), linear between rows
//   time, playing, speed, cameraMode, play(), pause(), setSpeed(s), setCameraMode('follow' | 'orbit'),
//   setRotorSlowdown(s), setLayer(name, visible)
//   pose(name)   {position: [x, y, z], quaternion: [x, y, z, w]} of "B1" ... "B4" in F0 at the
//                current time, from the CSV's state in double precision (src/kinematics.js: the
//                frame origins B, Q, P1, P2 and C01, C02, C03 = C02 Rz(theta3), C04 = C02 Rz(theta4);
//                the visual rotor slow-down does not change it)
//   runFrames(n, fps)  n frames of the playing loop at once (measurements); returns ms
//   stats()      the renderer's geometries, textures, programs and frames drawn
//   readyMs      performance.now() when the first frame was drawn

/** Creates window.acuavReplay with its error list before anything else can fail. */
export function createApi(win) {
  const api = {
    ready: false,
    errors: [],
    readyMs: NaN,
    duration: NaN,
    frameCount: 0,
  };
  const report = (e) => {
    const msg = e instanceof Error ? `${e.name}: ${e.message}` : String(e);
    api.errors.push(msg);
    const box = win.document.getElementById('fatal');
    if (box && !api.ready) {
      box.hidden = false;
      box.textContent = `The replay could not start: ${msg}`;
    }
  };
  api.reportError = report;
  win.addEventListener('error', (ev) => report(ev.error || ev.message));
  win.addEventListener('unhandledrejection', (ev) => report(ev.reason));
  win.acuavReplay = api;
  return api;
}

/** Fills in the API once the player exists. */
export function attachApi(api, player, scene, kin) {
  const rendered = () => {
    if (!api.ready) {
      api.ready = true;
      api.readyMs = performance.now();
    }
  };
  Object.assign(api, {
    duration: player.tEnd - player.t0,
    frameCount: player.data.n,
    t0: player.t0,
    tEnd: player.tEnd,
    setTime(t) {
      player.setTime(t);
      rendered();
    },
    play: () => player.play(),
    pause: () => player.pause(),
    setSpeed: (s) => player.setSpeed(s),
    setCameraMode(mode) {
      scene.setCameraMode(mode);
      player.drawNow();
    },
    setRotorSlowdown(s) {
      if (typeof s !== 'number' || !(s > 0 && s <= 1))
        throw new RangeError(`rotor slow-down: expected a number in (0, 1], got ${s}`);
      scene.rotorSlowdown = s;
      player.drawNow();
    },
    setLayer(name, visible) {
      scene.setLayer(name, visible);
      player.drawNow();
    },
    pose: (name) => kin.pose(name),
    runFrames(n, fps = 60, mode = 'play') {
      // n frames of the playing loop, synchronously, at a simulated clock of `fps` (for
      // measurements: time per frame, allocations per frame). Returns the wall time [ms].
      // mode 'update': the state and scene update only; 'render': only the renderer, same state.
      if (!Number.isInteger(n) || n < 1) throw new RangeError(`runFrames: expected a positive integer, got ${n}`);
      if (mode === 'update' || mode === 'render') {
        const start = performance.now();
        for (let i = 0; i < n; ++i) {
          if (mode === 'render') scene.render();
          else {
            player.time += 1 / fps;
            if (player.time > player.tEnd) player.time = player.t0;
            player.apply();
          }
        }
        if (mode === 'render') scene.renderer.getContext().finish();
        return performance.now() - start;
      }
      const was = player.playing;
      player.playing = true;
      const start = performance.now();
      let now = start;
      for (let i = 0; i < n; ++i) {
        now += 1000 / fps;
        player._now = now;
        player.step();
        if (!player.playing) player.play();  // wrap around at the end
      }
      player.playing = was;
      scene.renderer.getContext().finish();  // include the GPU's (software rasterizer's) work
      return performance.now() - start;
    },
    stats: () => scene.stats(),
  });
  Object.defineProperty(api, 'time', { get: () => player.time, enumerable: true });
  Object.defineProperty(api, 'playing', { get: () => player.playing, enumerable: true });
  Object.defineProperty(api, 'speed', { get: () => player.speed, enumerable: true });
  Object.defineProperty(api, 'cameraMode', { get: () => scene.cameraMode, enumerable: true });
  return rendered;
}
