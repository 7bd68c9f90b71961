#!/usr/bin/env node
// Draws the benchmark figure for the README: milliseconds per frame against triangle count for
// the report's ellipsoid (like the report's figure 4.1), native and wasm, from the JSON that
// `myomorph bench` and `npm run bench` print. Wasm rows carrying a `build` (simd128, scalar) make
// one series per build; older files without it make one `wasm` series.
//
//   node scripts/plot-bench.mjs native.json wasm.json > docs/benchmarks.svg

import { readFileSync } from 'node:fs';

const rows = process.argv.slice(2).flatMap((file) => JSON.parse(readFileSync(file, 'utf8')));
const label = (row) => (row.build ? `${row.engine} ${row.build}` : row.engine);
const bySeries = new Map();
for (const row of rows.filter((r) => r.scenario.startsWith('report-depth-'))) {
  bySeries.set(label(row), [...(bySeries.get(label(row)) ?? []), row]);
}
const points = [...bySeries.entries()];
const all = points.flatMap(([, series]) => series);
if (all.length === 0) throw new Error('no report-depth-* results in the given files');

const W = 640, H = 400, L = 70, R = 20, T = 30, B = 60;
const logX = (t) => Math.log10(t);
const xs = all.map((p) => logX(p.triangles));
const [x0, x1] = [Math.floor(Math.min(...xs)), Math.ceil(Math.max(...xs))];
const yMax = Math.max(...all.map((p) => p.ms_per_frame)) * 1.1;
const px = (t) => L + ((logX(t) - x0) / (x1 - x0)) * (W - L - R);
const py = (ms) => H - B - (ms / yMax) * (H - T - B);
const colours = { native: '#a3271f', wasm: '#1d5fd1', 'wasm simd128': '#1d5fd1', 'wasm scalar': '#7a9fd8' };

const out = [];
out.push(`<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 ${W} ${H}" font-family="sans-serif" font-size="12">`);
out.push(`<rect width="${W}" height="${H}" fill="white"/>`);
out.push(`<line x1="${L}" y1="${H - B}" x2="${W - R}" y2="${H - B}" stroke="black"/><line x1="${L}" y1="${T}" x2="${L}" y2="${H - B}" stroke="black"/>`);
for (let e = x0; e <= x1; e++) {
  out.push(`<text x="${px(10 ** e)}" y="${H - B + 18}" text-anchor="middle">10${String(e).split('').map((d) => '⁰¹²³⁴⁵⁶⁷⁸⁹'[Number(d)]).join('')}</text>`);
}
const step = yMax > 20 ? 5 : yMax > 8 ? 2 : 1;
for (let ms = 0; ms <= yMax; ms += step) {
  out.push(`<text x="${L - 8}" y="${py(ms) + 4}" text-anchor="end">${ms}</text><line x1="${L}" y1="${py(ms)}" x2="${W - R}" y2="${py(ms)}" stroke="#ddd"/>`);
}
out.push(`<text x="${(L + W - R) / 2}" y="${H - 20}" text-anchor="middle">triangles (subdivision depth 1–7), 900×900, flat, one light</text>`);
out.push(`<text transform="translate(18 ${(T + H - B) / 2}) rotate(-90)" text-anchor="middle">ms per frame</text>`);
points.forEach(([name, series], i) => {
  const colour = colours[name] ?? '#333';
  const sorted = [...series].sort((a, b) => a.triangles - b.triangles);
  out.push(`<polyline fill="none" stroke="${colour}" stroke-width="2" points="${sorted.map((p) => `${px(p.triangles)},${py(p.ms_per_frame)}`).join(' ')}"/>`);
  for (const p of sorted) out.push(`<circle cx="${px(p.triangles)}" cy="${py(p.ms_per_frame)}" r="3.5" fill="${colour}"/>`);
  out.push(`<text x="${L + 12}" y="${T + 14 + i * 16}" fill="${colour}">${name}</text>`);
});
out.push('</svg>');
console.log(out.join('\n'));
