#!/usr/bin/env node
// Runs every test suite in turn — Rust, types, unit, browser — and reports each; exits non-zero
// when any failed. The set-up (scripts/setup.mjs --test) has run before this.

import { spawnSync } from 'node:child_process';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const suites = [
  ['Rust workspace (cargo test)', 'cargo', ['test', '--workspace']],
  // The doc comments' links, private items' too, checked as rustdoc resolves them: a link to a
  // renamed or test-only item is an error, not a silently plain word.
  ['Rust documentation (cargo doc)', 'cargo', ['doc', '--no-deps', '--workspace', '--document-private-items'], { RUSTDOCFLAGS: '-D warnings' }],
  ['TypeScript types (tsc)', 'tsc', ['--noEmit']],
  ['unit and browser tests (vitest)', 'vitest', ['run']],
];

const results = [];
for (const [name, command, args, env = {}] of suites) {
  console.log(`\n[test] ${name}…`);
  const started = Date.now();
  const result = spawnSync(command, args, { cwd: root, stdio: 'inherit', env: { ...process.env, ...env } });
  const ok = result.status === 0;
  results.push({ name, ok, seconds: (Date.now() - started) / 1000 });
  if (result.error) console.error(`[test] could not run ${command}: ${result.error.message}`);
}

console.log('\n[test] summary');
for (const { name, ok, seconds } of results) {
  console.log(`[test]   ${ok ? 'passed' : 'FAILED'}  ${name} (${seconds.toFixed(1)} s)`);
}
const failed = results.filter((r) => !r.ok).length;
console.log(`suites: ${results.length - failed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
