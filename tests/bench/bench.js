// Times one release wasm build (`?build=simd128` or `?build=scalar`) on the same scenarios as
// `myomorph bench`: each frame is rendered by the wasm module and timed here, since wasm32 has no
// clock of its own.

const BUILDS = ['simd128', 'scalar'];

const WARMUP_FRAMES = 3;
const MIN_FRAMES = 15;
const MIN_MS = 1500;

function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  const mid = sorted.length >> 1;
  return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
}

async function run() {
  const query = new URLSearchParams(location.search);
  const build = query.get('build');
  if (!BUILDS.includes(build)) throw new Error(`?build= must be one of ${BUILDS.join(', ')}, got ${build}`);
  const { default: init, BenchScene, benchScenarios } = await import(`../pkg-${build}/myomorph_${build}.js`);
  await init();
  const only = query.get('scenario');
  const results = [];
  for (const name of benchScenarios()) {
    if (only && name !== only) continue;
    const scene = new BenchScene(name);
    for (let i = 0; i < WARMUP_FRAMES; i++) scene.renderFrame();
    const times = [];
    const started = performance.now();
    for (let i = 0; times.length < MIN_FRAMES || performance.now() - started < MIN_MS; i++) {
      const t0 = performance.now();
      scene.renderFrame();
      times.push(performance.now() - t0);
    }
    results.push({
      scenario: name,
      engine: 'wasm',
      triangles: scene.triangles(),
      width: scene.width(),
      height: scene.height(),
      shading: scene.shading(),
      ms_per_frame: Number(median(times).toFixed(3)),
      // The fastest frame, which moves less than the median on a busy machine (as natively).
      best_ms_per_frame: Number(Math.min(...times).toFixed(3)),
      frames_timed: times.length,
      build,
    });
    scene.free();
  }
  return results;
}

window.benchmark = run().catch((error) => ({ error: String(error) }));
window.benchmark.then((r) => (document.getElementById('result').textContent = JSON.stringify(r, null, 2)));
