import { defineConfig, type Plugin } from 'vite';

/**
 * The built page's Content-Security-Policy: no eval, no inline script, wasm compilation only,
 * workers only from the page's own files (the renderer runs in one).
 * Added at build time only, because the dev server injects styles that a strict policy forbids.
 */
export const CONTENT_SECURITY_POLICY = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self'",
  "style-src 'self'",
  "img-src 'self' data: blob:",
  "media-src 'self' blob:",
  "connect-src 'self' https:",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'none'",
].join('; ');

function contentSecurityPolicy(): Plugin {
  return {
    name: 'myomorph-csp',
    apply: 'build',
    transformIndexHtml: () => [
      { tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: CONTENT_SECURITY_POLICY }, injectTo: 'head-prepend' },
    ],
  };
}

// Relative URLs everywhere, so dist/ works unchanged from any sub-path of any static server.
export default defineConfig({
  base: './',
  plugins: [contentSecurityPolicy()],
  // The render worker imports modules (the wasm glue), so it is bundled as an ES module worker.
  worker: { format: 'es' },
  build: {
    outDir: 'dist',
    target: 'es2022',
    assetsInlineLimit: 0,
    modulePreload: { polyfill: false },
  },
  server: {
    host: 'localhost',
  },
});
