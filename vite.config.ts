import { defineConfig } from 'vitest/config';
import { resolve } from 'node:path';

export default defineConfig({
  build: {
    // Parallel work on one machine builds into separate folders (CHAOS_OUT_DIR); CI uses dist/.
    outDir: process.env.CHAOS_OUT_DIR ?? 'dist',
    target: 'es2022',
    chunkSizeWarningLimit: 800,
    rollupOptions: {
      input: {
        main: resolve(import.meta.dirname, 'index.html'),
        render: resolve(import.meta.dirname, 'render.html'),
      },
    },
  },
  worker: { format: 'es' },
  test: {
    include: ['tests/**/*.test.ts', 'bench/**/*.test.ts'],
    environment: 'node',
    testTimeout: 30000,
    reporters: ['default', ['json', { outputFile: 'test-results/vitest.json' }]],
  },
});
