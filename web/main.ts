// Boots the page: one Store, the wasm Engine drawing it, and the controls writing to it.

import { Engine } from './engine';
import { Store } from './state';

const MAX_DEVICE_PIXEL_RATIO = 2;

function element<T extends HTMLElement>(id: string, type: new () => T): T {
  const found = document.getElementById(id);
  if (!(found instanceof type)) throw new Error(`The page is missing its #${id} element.`);
  return found;
}

function showAlert(message: string): void {
  const alert = element('alert', HTMLDivElement);
  alert.textContent = message;
  alert.hidden = false;
}

async function main(): Promise<void> {
  const canvas = element('view', HTMLCanvasElement);
  const stats = element('stats', HTMLParagraphElement);
  const degree = element('degree', HTMLInputElement);
  const degreeValue = element('degree-value', HTMLOutputElement);

  const store = new Store();
  const engine = await Engine.create(canvas);

  let pending = 0;
  const requestDraw = (): void => {
    if (pending) return;
    pending = requestAnimationFrame(() => {
      pending = 0;
      const frame = engine.draw();
      stats.textContent = `${frame.triangles.toLocaleString()} triangles · ${frame.ms.toFixed(1)} ms`;
      document.body.dataset.frames = String(Number(document.body.dataset.frames ?? 0) + 1);
    });
  };

  const apply = (): void => {
    try {
      engine.setState(store.state);
    } catch (error) {
      showAlert(error instanceof Error ? error.message : String(error));
    }
    const d = store.state.degree;
    degree.value = String(d);
    degreeValue.textContent = `${Math.round(d * 100)}%`;
    canvas.setAttribute(
      'aria-label',
      d === 0 ? 'A fusiform muscle, relaxed' : `A fusiform muscle, contracted isotonically to ${Math.round(d * 100)}%`,
    );
    requestDraw();
  };

  const fitCanvas = (): void => {
    const ratio = Math.min(window.devicePixelRatio || 1, MAX_DEVICE_PIXEL_RATIO);
    const width = Math.max(1, Math.round(canvas.clientWidth * ratio));
    const height = Math.max(1, Math.round(canvas.clientHeight * ratio));
    if (canvas.width !== width || canvas.height !== height) {
      canvas.width = width;
      canvas.height = height;
      engine.resize(width, height);
      requestDraw();
    }
  };

  degree.addEventListener('input', () => store.update({ degree: Number(degree.value) }));
  store.subscribe(apply);
  new ResizeObserver(fitCanvas).observe(canvas);
  fitCanvas();
  apply();
}

main().catch((error: unknown) => {
  showAlert(`Myomorph could not start: ${error instanceof Error ? error.message : String(error)}`);
});
