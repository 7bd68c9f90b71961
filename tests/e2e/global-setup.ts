// Builds the static site once and serves dist/ from a sub-path, the way a course's web server
// would host it, so every browser test also proves the build works away from the root.

import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import type { TestProject } from 'vitest/node';
import { serveStatic } from '../../scripts/static-server.mjs';

export const SUB_PATH = '/courses/anatomy/myomorph/';

declare module 'vitest' {
  export interface ProvidedContext {
    baseUrl: string;
  }
}

export default async function setup(project: TestProject): Promise<() => Promise<void>> {
  const root = join(import.meta.dirname, '..', '..');
  const build = spawnSync('npx', ['vite', 'build', '--logLevel', 'warn'], { cwd: root, stdio: 'inherit' });
  if (build.status !== 0) throw new Error(`vite build failed (exit code ${build.status})`);
  const server = await serveStatic(join(root, 'dist'), SUB_PATH, root);
  project.provide('baseUrl', `${server.origin}${SUB_PATH}`);
  return server.close;
}
