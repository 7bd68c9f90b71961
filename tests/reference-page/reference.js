// Renders every reference scene with one release wasm build (`?build=simd128` or `?build=scalar`)
// and hands the RGBA frames to the browser test (tests/e2e/reference-images.test.ts), which
// compares them with tests/reference/.

const BUILDS = ['simd128', 'scalar'];

function base64(bytes) {
  let binary = '';
  for (let i = 0; i < bytes.length; i += 0x8000) {
    binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  }
  return btoa(binary);
}

async function run() {
  const build = new URLSearchParams(location.search).get('build');
  if (!BUILDS.includes(build)) throw new Error(`?build= must be one of ${BUILDS.join(', ')}, got ${build}`);
  const { default: init, ReferenceScene, referenceScenes } = await import(`../pkg-${build}/myomorph_${build}.js`);
  const wasm = await init();
  const frames = [];
  for (const name of referenceScenes()) {
    const scene = new ReferenceScene(name);
    const rgba = new Uint8Array(wasm.memory.buffer, scene.framePtr(), scene.frameLen());
    frames.push({ name, width: scene.width(), height: scene.height(), rgba: base64(rgba) });
    scene.free();
  }
  return frames;
}

window.referenceFrames = run().catch((error) => ({ error: String(error) }));
window.referenceFrames.then((r) => {
  document.getElementById('result').textContent = r.error ?? `${r.length} scenes rendered`;
});
