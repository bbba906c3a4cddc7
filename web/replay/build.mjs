// Builds the page template of `acuav replay`: bundles src/main.js with three.js (esbuild, one
// minified IIFE) and inlines it into template.html. The CLI then fills in the title and the data
// (<!--ACUAV_TITLE-->, <!--ACUAV_DATA-->).
//
//   node build.mjs --out FILE.html [--modules DIR/node_modules]
//
// --modules: where `npm ci` put the packages (CMake runs it in the build directory); default:
// node_modules beside this file. Exit 1 with one line on any failure.

import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));

function die(msg) {
  console.error(`build.mjs: ${msg}`);
  process.exit(1);
}

function arg(name, fallback) {
  const i = process.argv.indexOf(name);
  if (i < 0) return fallback;
  if (i + 1 >= process.argv.length) die(`${name}: expected a value`);
  return process.argv[i + 1];
}

const out = arg('--out');
if (!out) die('usage: node build.mjs --out FILE.html [--modules DIR/node_modules]');
const modules = path.resolve(arg('--modules', path.join(here, 'node_modules')));
const require = createRequire(path.join(modules, 'noop.js'));
let esbuild;
try {
  esbuild = require('esbuild');
} catch (e) {
  die(`cannot load esbuild from ${modules} (run npm ci in web/replay): ${e.message}`);
}

const result = await esbuild.build({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: 'es2020',
  write: false,
  nodePaths: [modules],
  legalComments: 'eof',
  logLevel: 'warning',
}).catch((e) => die(`esbuild failed: ${e.message}`));
const script = result.outputFiles[0].text;

// Inline-script hazards: the HTML parser would end or re-enter the script element.
for (const bad of ['</script', '<!--', '<script']) {
  if (script.toLowerCase().includes(bad)) die(`the bundle contains '${bad}', which cannot be inlined`);
}
const template = readFileSync(path.join(here, 'template.html'), 'utf8');
const marker = '<!--ACUAV_SCRIPT-->';
const parts = template.split(marker);
if (parts.length !== 2) die(`template.html: expected one ${marker}, found ${parts.length - 1}`);
const page = parts[0] + script + parts[1];
for (const m of ['<!--ACUAV_DATA-->']) {
  if (page.split(m).length !== 2) die(`template.html: expected exactly one ${m}`);
}
mkdirSync(path.dirname(path.resolve(out)), { recursive: true });
writeFileSync(out, page);
console.log(`build.mjs: wrote ${out} (${(page.length / 1024).toFixed(0)} kB, script ${(script.length / 1024).toFixed(0)} kB)`);
