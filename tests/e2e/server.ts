// A minimal static file server for the browser tests: serves one folder under a URL prefix,
// with the right MIME types (application/wasm enables streaming compilation) and nothing else.
// Extra roots let a test reach fixtures under /fixtures/.

import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, sep } from 'node:path';
import type { AddressInfo } from 'node:net';

const TYPES: Record<string, string> = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.json': 'application/json',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.obj': 'text/plain; charset=utf-8',
  '.gltf': 'model/gltf+json',
  '.glb': 'model/gltf-binary',
};

export interface StaticServer {
  origin: string;
  close: () => Promise<void>;
}

async function resolveFile(folder: string, relativePath: string): Promise<string | null> {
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

export async function serveStatic(folder: string, prefix: string, repoRoot: string): Promise<StaticServer> {
  const fixtures = join(repoRoot, 'tests');
  const server = createServer(async (request, response) => {
    const url = new URL(request.url ?? '/', 'http://localhost');
    let file: string | null = null;
    if (url.pathname.startsWith(prefix)) file = await resolveFile(folder, url.pathname.slice(prefix.length));
    else if (url.pathname.startsWith('/tests/')) file = await resolveFile(fixtures, url.pathname.slice('/tests/'.length));
    if (!file) {
      response.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
      return;
    }
    const body = await readFile(file);
    response
      .writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream', 'cache-control': 'no-store' })
      .end(body);
  });
  await new Promise<void>((resolve) => server.listen(0, '127.0.0.1', resolve));
  const { port } = server.address() as AddressInfo;
  return {
    origin: `http://127.0.0.1:${port}`,
    close: () => new Promise((resolve) => server.close(() => resolve())),
  };
}
