import { defineConfig } from 'vite';

// Relative URLs everywhere, so dist/ works unchanged from any sub-path of any static server.
export default defineConfig({
  base: './',
  build: {
    outDir: 'dist',
    target: 'es2022',
    assetsInlineLimit: 0,
  },
  server: {
    host: 'localhost',
  },
});
