// A minimal static file server for the browser tests and the wasm benchmark: serves one folder
// under a URL prefix, and the repository's tests/ folder under /tests/, with the right MIME types
// (application/wasm enables streaming compilation) and nothing else.

import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, sep } from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.json': 'application/json',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.obj': 'text/plain; charset=utf-8',
  '.gltf': 'model/gltf+json',
  '.glb': 'model/gltf-binary',
};

async function resolveFile(folder, relativePath) {
  const path = normalize(join(folder, decodeURIComponent(relativePath)));
  if (!path.startsWith(folder + sep) && path !== folder) return null;
  try {
    const info = await stat(path);
    if (info.isDirectory()) return resolveFile(folder, join(relativePath, 'index.html'));
    return path;
  } catch {
    return null;
  }
}

/**
 * @param {string} folder served under `prefix`
 * @param {string} prefix URL path prefix, starting and ending with '/'
 * @param {string} repoRoot its tests/ folder is served under /tests/
 * @returns {Promise<{ origin: string, close: () => Promise<void> }>}
 */
export async function serveStatic(folder, prefix, repoRoot) {
  const fixtures = join(repoRoot, 'tests');
  const server = createServer(async (request, response) => {
    const url = new URL(request.url ?? '/', 'http://localhost');
    let file = null;
    if (url.pathname.startsWith('/tests/')) file = await resolveFile(fixtures, url.pathname.slice('/tests/'.length));
    else if (url.pathname.startsWith(prefix)) file = await resolveFile(folder, url.pathname.slice(prefix.length));
    if (!file) {
      response.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
      return;
    }
    const body = await readFile(file);
    response
      .writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream', 'cache-control': 'no-store' })
      .end(body);
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  const { port } = server.address();
  return {
    origin: `http://127.0.0.1:${port}`,
    close: () => new Promise((resolve) => server.close(() => resolve())),
  };
}
