//! Vite build of the studio front end; `npm run dev` proxies /api to a running `flexteam studio`.
import { defineConfig } from 'vitest/config';
import react from '@vitejs/plugin-react';

// The studio server to proxy to in development (FLEXTEAM_STUDIO=http://127.0.0.1:7878).
const studio = process.env.FLEXTEAM_STUDIO ?? 'http://127.0.0.1:7878';

export default defineConfig({
  plugins: [react()],
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, chunkSizeWarningLimit: 2500 },
  server: {
    proxy: { '/api': { target: studio, ws: true, changeOrigin: true } },
  },
  test: {
    include: ['src/**/*.test.ts'],
    environment: 'node',
  },
});
