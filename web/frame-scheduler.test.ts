import { describe, expect, it } from 'vitest';
import { FrameScheduler } from './frame-scheduler';

/** A scheduler whose animation frames and renders the test completes by hand. */
function harness() {
  const frames: (() => void)[] = [];
  const renders: { finish(): void }[] = [];
  const errors: unknown[] = [];
  const scheduler = new FrameScheduler(
    () => new Promise<void>((resolve) => renders.push({ finish: resolve })),
    (error) => errors.push(error),
    (run) => frames.push(run),
  );
  const nextAnimationFrame = () => frames.shift()?.();
  const settle = () => new Promise((resolve) => setTimeout(resolve, 0));
  return { scheduler, frames, renders, errors, nextAnimationFrame, settle };
}

describe('frame scheduler', () => {
  it('renders requests that arrive during a frame as one next frame, not one each', async () => {
    const { scheduler, frames, renders, nextAnimationFrame, settle } = harness();
    scheduler.request();
    scheduler.request();
    expect(frames, 'requests before the animation frame share it').toHaveLength(1);
    nextAnimationFrame();
    expect(renders).toHaveLength(1);
    for (let i = 0; i < 5; i++) scheduler.request();
    expect(frames, 'nothing starts while a frame renders').toHaveLength(0);
    renders[0]!.finish();
    await settle();
    expect(frames, 'the five requests made during the frame wait for one more').toHaveLength(1);
    nextAnimationFrame();
    renders[1]!.finish();
    await settle();
    expect(renders).toHaveLength(2);
    expect(frames, 'no frame is wanted once the latest state is shown').toHaveLength(0);
  });

  it('runs a callback after the first frame that started after its request', async () => {
    const { scheduler, renders, nextAnimationFrame, settle } = harness();
    const order: string[] = [];
    scheduler.request(() => order.push('first'));
    nextAnimationFrame();
    scheduler.request(() => order.push('second'));
    renders[0]!.finish();
    await settle();
    expect(order, 'the second request waits for the frame that shows it').toEqual(['first']);
    nextAnimationFrame();
    renders[1]!.finish();
    await settle();
    expect(order).toEqual(['first', 'second']);
  });

  it('keeps going after a frame fails, reporting the error', async () => {
    const errors: unknown[] = [];
    const frames: (() => void)[] = [];
    let calls = 0;
    const scheduler = new FrameScheduler(
      () => (++calls === 1 ? Promise.reject(new Error('lost')) : Promise.resolve()),
      (error) => errors.push(error),
      (run) => frames.push(run),
    );
    let replied = false;
    scheduler.request(() => (replied = true));
    frames.shift()?.();
    await new Promise((resolve) => setTimeout(resolve, 0));
    expect(errors.map(String)).toEqual(['Error: lost']);
    expect(replied, 'a failed frame still answers its callbacks').toBe(true);
    scheduler.request();
    frames.shift()?.();
    expect(calls).toBe(2);
  });

  it('says when it is idle, and at the latest after the timeout while frames keep coming', async () => {
    const { scheduler, renders, nextAnimationFrame, settle } = harness();
    await scheduler.whenIdle(10_000);
    scheduler.request();
    let idle = false;
    void scheduler.whenIdle(10_000).then(() => (idle = true));
    nextAnimationFrame();
    await settle();
    expect(idle, 'not idle while a frame renders').toBe(false);
    renders[0]!.finish();
    await settle();
    expect(idle).toBe(true);

    scheduler.request();
    nextAnimationFrame();
    const started = performance.now();
    await scheduler.whenIdle(30);
    expect(performance.now() - started, 'the wait ends at the timeout').toBeGreaterThanOrEqual(25);
    renders[1]!.finish();
  });
});
