// Loads one `acuav replay` page in headless Debian chromium (puppeteer-core) and checks that it
// becomes ready with no console error, no page error and no failed request. Used by
// scripts/test_main_job.sh on the main job's replay.html; the full battery is test/replay.test.mjs
// (this file is not in test/: `node --test test/` runs every module there).
//
//   node check_page.mjs PAGE.html
//   ACUAV_NODE_MODULES  where npm ci put puppeteer-core (default: ./node_modules)
//   ACUAV_CHROMIUM      the browser (default /usr/bin/chromium)
//
// Prints one JSON line {"ready": true, "frames": N, "duration": D, "readyMs": T} and exits 0, or
// prints the problems and exits 1.
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const file = process.argv[2];
if (!file) {
  console.error('usage: node check_page.mjs PAGE.html');
  process.exit(2);
}
const modules = process.env.ACUAV_NODE_MODULES || path.join(here, 'node_modules');
const puppeteer = createRequire(path.join(modules, 'noop.js'))('puppeteer-core');

const browser = await puppeteer.launch({
  executablePath: process.env.ACUAV_CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--no-first-run', '--disable-quic'],
});
let status = 1;
try {
  const page = await browser.newPage();
  const problems = [];
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console.error: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()}`));
  await page.goto(pathToFileURL(path.resolve(file)).href, { waitUntil: 'load' });
  await page.waitForFunction(
    'window.acuavReplay && (window.acuavReplay.ready || window.acuavReplay.errors.length > 0)',
    { timeout: 20000 });
  const info = await page.evaluate(() => ({
    ready: window.acuavReplay.ready, errors: window.acuavReplay.errors,
    frames: window.acuavReplay.frameCount, duration: window.acuavReplay.duration,
    readyMs: window.acuavReplay.readyMs,
  }));
  problems.push(...info.errors.map((e) => `acuavReplay.errors: ${e}`));
  if (info.ready !== true) problems.push('window.acuavReplay.ready is not true');
  if (!(info.frames > 0)) problems.push(`no frames (frameCount ${info.frames})`);
  if (problems.length) {
    console.error(`check_page.mjs: ${file}:\n  ${problems.join('\n  ')}`);
  } else {
    console.log(JSON.stringify({ ready: info.ready, frames: info.frames, duration: info.duration,
      readyMs: Math.round(info.readyMs) }));
    status = 0;
  }
} finally {
  await browser.close();
}
process.exit(status);
