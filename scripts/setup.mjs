#!/usr/bin/env node
// Brings a fresh machine (Node 20, npm, rustup with stable Rust) to a built Myomorph, installing
// only what is missing, then builds each wasm package (simd128 and scalar, shipped and with the
// test scenes) whose sources or flags changed.
//
//   node scripts/setup.mjs            set-up for `npm start`
//   node scripts/setup.mjs --test     also makes sure a Chromium exists for the browser tests
//
// Every step checks before it acts, so a second run takes a second or two.

import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, readdirSync, renameSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const forTests = process.argv.includes('--test');

// The rasterizer's triangle loops (one per shading, with and without multisampling) are kept
// out of line. Each has one caller, and wasm-opt inlines any such function whatever its size
// (`--one-caller-inline-max-function-size` is unlimited by default), which made one 280 kB
// function of all six: a browser compiles a function whole at its first call and optimises it
// whole once it runs hot, so the first frames waited on code for five loops they never ran,
// and wasm-opt itself took 8 minutes instead of 1. The pass must come before -O3 (passes run in
// order), and it matches the name section, which the packages keep until wasm-opt drops it.
// `web/wasm-size.test.ts` checks that no function of the built packages grows that large again.
// Features every supported browser has; the builds differ only in wasm SIMD.
const WASM_OPT_ARGS = ['--no-inline=*::render::triangles::triangles::*', '-O3', '--enable-bulk-memory', '--enable-nontrapping-float-to-int', '--enable-sign-ext', '--enable-mutable-globals'];

/**
 * The wasm packages. `web/pkg-<flavour>/` are the shipped ones: browsers with wasm SIMD load
 * simd128, the rest (Safari before 16.4, for one) load scalar (web/wasm-build.ts chooses).
 * `tests/pkg-<flavour>/` are the same code with the `scenes` feature, whose benchmark and
 * reference scenes the browser tests and `npm run bench` render; the shipped builds leave them
 * out. Each flavour has its own cargo target directory, `target/wasm-<flavour>/`: the flavours'
 * flags differ, and a shared one would recompile every crate for each build on every set-up.
 * A flavour's two builds share theirs, so only the two Myomorph crates build twice.
 */
const FLAVOURS = [
  { flavour: 'simd128', rustflags: '-C target-feature=+simd128', wasmOpt: [...WASM_OPT_ARGS, '--enable-simd'] },
  { flavour: 'scalar', rustflags: '', wasmOpt: WASM_OPT_ARGS },
];
const WASM_BUILDS = FLAVOURS.flatMap((f) => [
  { ...f, dir: 'web', features: [] },
  { ...f, dir: 'tests', features: ['scenes'] },
]);

// Progress goes to stderr, so that commands after the set-up (`npm run bench`) own stdout.
function say(message) {
  console.error(`[setup] ${message}`);
}

function fail(message) {
  console.error(`[setup] ${message}`);
  process.exit(1);
}

/** Runs a command with inherited output; exits the set-up when it fails. */
function run(command, args, what, env = process.env) {
  say(what);
  const started = Date.now();
  const result = spawnSync(command, args, { cwd: root, stdio: 'inherit', env });
  if (result.error) fail(`${what} failed: ${result.error.message}`);
  if (result.status !== 0) fail(`${what} failed (exit code ${result.status}).`);
  say(`  done in ${((Date.now() - started) / 1000).toFixed(1)} s`);
}

/** Runs a command quietly and returns its stdout, or null when it cannot run or fails. */
function probe(command, args) {
  const result = spawnSync(command, args, { cwd: root, encoding: 'utf8', env: process.env });
  return result.status === 0 ? result.stdout.trim() : null;
}

function nodePackages() {
  const marker = join(root, 'node_modules', '.package-lock.json');
  const lock = join(root, 'package-lock.json');
  if (existsSync(marker) && existsSync(lock) && statSync(marker).mtimeMs >= statSync(lock).mtimeMs) return;
  const npm = process.platform === 'win32' ? 'npm.cmd' : 'npm';
  if (existsSync(lock)) run(npm, ['ci', '--no-audit', '--no-fund'], 'Installing node packages (npm ci)…');
  else run(npm, ['install', '--no-audit', '--no-fund'], 'Installing node packages (npm install)…');
}

function rustToolchain() {
  if (probe('cargo', ['--version']) === null) {
    fail('cargo was not found. Install Rust with rustup (https://rustup.rs), then run this again.');
  }
  const targets = probe('rustup', ['target', 'list', '--installed']);
  if (targets === null) {
    say('rustup not found; assuming the wasm32-unknown-unknown target is installed.');
  } else if (!targets.split('\n').includes('wasm32-unknown-unknown')) {
    run('rustup', ['target', 'add', 'wasm32-unknown-unknown'], 'Adding the Rust target wasm32-unknown-unknown…');
  }
}

/** The exact wasm-bindgen version the wasm crate pins (`=X.Y.Z`); the CLI must match it. */
function pinnedWasmBindgen() {
  const manifest = readFileSync(join(root, 'rust', 'wasm', 'Cargo.toml'), 'utf8');
  const match = manifest.match(/^wasm-bindgen\s*=\s*"=([0-9.]+)"/m);
  if (!match) fail('rust/wasm/Cargo.toml must pin wasm-bindgen as "=X.Y.Z".');
  return match[1];
}

function wasmTools() {
  const version = pinnedWasmBindgen();
  const installed = probe('wasm-bindgen', ['--version']);
  if (installed !== `wasm-bindgen ${version}`) {
    run(
      'cargo',
      ['install', 'wasm-bindgen-cli', '--version', version],
      `Installing wasm-bindgen-cli ${version} (found: ${installed ?? 'none'}); this compiles for 2-3 minutes…`,
    );
  }
  if (probe('wasm-pack', ['--version']) === null) {
    run('cargo', ['install', 'wasm-pack'], 'Installing wasm-pack; this compiles for 2-3 minutes…');
  }
  if (probe('wasm-opt', ['--version']) === null) {
    fail('wasm-opt is not on PATH. Run this through npm (`npm start`), which puts node_modules/.bin (binaryen) on PATH.');
  }
}

/** Hash of everything that goes into a wasm package, its flags included, so an unchanged build is skipped. */
function wasmSourceHash(build) {
  const hash = createHash('sha256');
  hash.update(JSON.stringify({ rustflags: build.rustflags, wasmOpt: build.wasmOpt, features: build.features }));
  const visit = (path) => {
    for (const entry of readdirSync(path, { withFileTypes: true }).sort((a, b) => a.name.localeCompare(b.name))) {
      const full = join(path, entry.name);
      if (entry.isDirectory()) {
        if (entry.name !== 'target' && entry.name !== 'fuzz' && entry.name !== 'cli') visit(full);
      } else {
        hash.update(relative(root, full));
        hash.update(readFileSync(full));
      }
    }
  };
  visit(join(root, 'rust'));
  for (const file of ['Cargo.toml', 'Cargo.lock', '.cargo/config.toml']) {
    if (existsSync(join(root, file))) hash.update(readFileSync(join(root, file)));
  }
  return hash.digest('hex');
}

/**
 * Builds `<dir>/pkg-<flavour>/myomorph_<flavour>.js` and its `_bg.wasm`. wasm-pack compiles and
 * binds (its own wasm-opt step is off in rust/wasm/Cargo.toml, since it would give every build
 * the same flags); wasm-opt then runs here with the build's own.
 */
function wasmPackage(build) {
  const name = `${build.dir}/pkg-${build.flavour}`;
  const pkgDir = join(root, build.dir, `pkg-${build.flavour}`);
  const outName = `myomorph_${build.flavour}`;
  const wasm = join(pkgDir, `${outName}_bg.wasm`);
  const stamp = join(pkgDir, '.source-hash');
  const hash = wasmSourceHash(build);
  if (existsSync(wasm) && existsSync(stamp) && readFileSync(stamp, 'utf8') === hash) {
    say(`wasm package ${name} is up to date.`);
    return;
  }
  // RUSTFLAGS set here, even empty, overrides any in the environment or a cargo config, so each
  // build gets exactly the flags its hash covers.
  const env = { ...process.env, RUSTFLAGS: build.rustflags, CARGO_TARGET_DIR: join(root, 'target', `wasm-${build.flavour}`) };
  delete env.CARGO_ENCODED_RUSTFLAGS;
  const features = build.features.length > 0 ? ['--', '--features', build.features.join(',')] : [];
  run(
    'wasm-pack',
    ['build', 'rust/wasm', '--release', '--target', 'web', '--out-dir', `../../${build.dir}/pkg-${build.flavour}`, '--out-name', outName, '--no-pack', ...features],
    `Building the wasm package ${name} (release${build.features.length > 0 ? `, features ${build.features.join(', ')}` : ''})…`,
    env,
  );
  const optimised = join(pkgDir, `${outName}_bg.opt.wasm`);
  run('wasm-opt', [wasm, '-o', optimised, ...build.wasmOpt], `Optimising the wasm package ${name} (wasm-opt ${build.wasmOpt.join(' ')})…`);
  renameSync(optimised, wasm);
  writeFileSync(stamp, hash);
}

/** The browser tests drive a system Chromium; they never download one. */
function chromium() {
  const chosen = process.env.MYOMORPH_CHROMIUM;
  if (chosen) {
    if (!existsSync(chosen)) fail(`MYOMORPH_CHROMIUM points at ${chosen}, which does not exist.`);
    return;
  }
  if (existsSync('/usr/bin/chromium')) return;
  const canApt = process.platform === 'linux' && probe('apt-get', ['--version']) !== null && process.getuid?.() === 0;
  if (!canApt) {
    fail(
      'The browser tests need Chromium. Install it (Debian/Ubuntu: `apt-get install chromium`) ' +
        'or set MYOMORPH_CHROMIUM to the path of a Chromium or Chrome binary.',
    );
  }
  run('apt-get', ['update'], 'Updating the Debian package lists for Chromium…');
  run('apt-get', ['install', '-y', 'chromium'], 'Installing Debian’s chromium for the browser tests…');
}

nodePackages();
rustToolchain();
wasmTools();
for (const build of WASM_BUILDS) wasmPackage(build);
if (forTests) chromium();
say('ready.');
