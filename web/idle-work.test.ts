import { describe, expect, it } from 'vitest';
import { IdleWork } from './idle-work';
import { CallQueue } from './render-core';
import type { Renderer } from './render-protocol';

/** Idle work whose tasks the test runs by hand, with `slices` slices of work to do. */
function harness(slices: number) {
  const tasks: (() => void)[] = [];
  const done: number[] = [];
  let left = slices;
  const work = new IdleWork(
    () => {
      done.push(slices - left);
      left -= 1;
      return left > 0;
    },
    (run) => tasks.push(run),
  );
  const nextTask = () => tasks.shift()?.();
  return { work, tasks, done, nextTask };
}

describe('idle work', () => {
  it('does a slice a task once a call has ended, until none is left', () => {
    const { work, tasks, done, nextTask } = harness(3);
    expect(tasks, 'nothing before the first call').toHaveLength(0);
    work.begin();
    work.end();
    expect(tasks).toHaveLength(1);
    expect(done, 'each slice in a task of its own, not in the call').toEqual([]);
    nextTask();
    expect(done).toEqual([0]);
    nextTask();
    nextTask();
    expect(done).toEqual([0, 1, 2]);
    expect(tasks, 'nothing once no work is left').toHaveLength(0);
  });

  it('does no slice while a call is in progress, and goes on after it', () => {
    const { work, tasks, done, nextTask } = harness(3);
    work.begin();
    work.end();
    nextTask();
    expect(done).toEqual([0]);
    // A call comes before the next slice's task runs: the slice waits for it.
    work.begin();
    nextTask();
    expect(done, 'no slice during the call').toEqual([0]);
    expect(tasks).toHaveLength(0);
    // Two calls overlapping: the work waits for both.
    work.begin();
    work.end();
    expect(tasks).toHaveLength(0);
    work.end();
    nextTask();
    expect(done).toEqual([0, 1]);
    nextTask();
    expect(done).toEqual([0, 1, 2]);
  });

  it('stops at a slice that fails, costing only the work ahead', () => {
    const tasks: (() => void)[] = [];
    let calls = 0;
    const work = new IdleWork(
      () => {
        calls += 1;
        throw new Error('the viewer is gone');
      },
      (run) => tasks.push(run),
    );
    work.begin();
    work.end();
    expect(() => tasks.shift()?.()).not.toThrow();
    expect(calls).toBe(1);
    expect(tasks).toHaveLength(0);
  });

  it('runs between the calls of a CallQueue, never during one', async () => {
    const log: string[] = [];
    let finish = (): void => {};
    // The two methods the test calls; the queue calls nothing else.
    const core = {
      draw: () => {
        log.push('draw');
        return new Promise<void>((resolve) => (finish = resolve));
      },
      resize: () => log.push('resize'),
    } as unknown as Renderer;
    const tasks: (() => void)[] = [];
    let left = 2;
    const slice = () => {
      log.push('slice');
      left -= 1;
      return left > 0;
    };
    const queue = new CallQueue(core, slice, (run) => tasks.push(run));
    const drawn = queue.run('draw', [false]);
    const resized = queue.run('resize', [10, 10]);
    await Promise.resolve();
    await Promise.resolve();
    expect(log).toEqual(['draw']);
    expect(tasks, 'no slice while the frame is drawn').toHaveLength(0);
    finish();
    await drawn;
    await resized;
    // Let the queue's tail settle.
    for (let i = 0; i < 5; i++) await Promise.resolve();
    expect(log).toEqual(['draw', 'resize']);
    expect(tasks).toHaveLength(1);
    tasks.shift()?.();
    tasks.shift()?.();
    expect(log).toEqual(['draw', 'resize', 'slice', 'slice']);
    expect(tasks).toHaveLength(0);
  });
});
