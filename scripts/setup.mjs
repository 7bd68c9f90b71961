#!/usr/bin/env node
// Brings a fresh machine (Node 20, npm, rustup with stable Rust) to a built Myomorph, installing
// only what is missing, then builds the wasm package when its sources changed.
//
//   node scripts/setup.mjs            set-up for `npm start`
//   node scripts/setup.mjs --test     also makes sure a Chromium exists for the browser tests
//
// Every step checks before it acts, so a second run takes a second or two.

import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, readdirSync, statSync, writeFileSync, mkdirSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const forTests = process.argv.includes('--test');
const pkgDir = join(root, 'web', 'pkg');

// Progress goes to stderr, so that commands after the set-up (`npm run bench`) own stdout.
function say(message) {
  console.error(`[setup] ${message}`);
}

function fail(message) {
  console.error(`[setup] ${message}`);
  process.exit(1);
}

/** Runs a command with inherited output; exits the set-up when it fails. */
function run(command, args, what) {
  say(what);
  const started = Date.now();
  const result = spawnSync(command, args, { cwd: root, stdio: 'inherit', env: process.env });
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

/** Hash of everything that goes into the wasm package, so unchanged sources skip the build. */
function wasmSourceHash() {
  const hash = createHash('sha256');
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

function wasmPackage() {
  const stamp = join(pkgDir, '.source-hash');
  const hash = wasmSourceHash();
  if (existsSync(join(pkgDir, 'myomorph_wasm_bg.wasm')) && existsSync(stamp) && readFileSync(stamp, 'utf8') === hash) {
    say('wasm package is up to date.');
    return;
  }
  run(
    'wasm-pack',
    ['build', 'rust/wasm', '--release', '--target', 'web', '--out-dir', '../../web/pkg', '--out-name', 'myomorph_wasm', '--no-pack'],
    'Building the wasm package (release)…',
  );
  mkdirSync(pkgDir, { recursive: true });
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
wasmPackage();
if (forTests) chromium();
say('ready.');
