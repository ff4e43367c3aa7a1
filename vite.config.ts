import { defineConfig } from 'vitest/config';
import { VitePWA } from 'vite-plugin-pwa';
import { resolve } from 'node:path';

/**
 * Files the service worker caches only when the app first uses them, instead of downloading them all at
 * install: the ffmpeg core and the video muxer for video export, and three.js (with the renderer built on
 * it), which the first frame does without. Everything else is precached, so after one visit the app opens
 * offline; three.js loads right after the first frame, so that visit caches it too.
 */
const ON_USE_CHUNKS = ['three', 'glRenderer', 'webcodecs'];
// a RegExp, not a function: Workbox copies the pattern into the worker's source
const ON_USE = new RegExp(`/(ffmpeg/|assets/(${ON_USE_CHUNKS.join('|')})[^/]*$)`);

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
  plugins: [
    VitePWA({
      // the app registers the service worker itself, after the first frame (src/ui/offline.ts)
      injectRegister: false,
      registerType: 'autoUpdate',
      includeAssets: ['favicon.svg'],
      manifest: {
        name: 'Chaos',
        short_name: 'Chaos',
        description: 'Explore, render and animate fractals',
        start_url: '/',
        scope: '/',
        display: 'standalone',
        orientation: 'any',
        background_color: '#000000',
        theme_color: '#12141a',
        icons: [
          { src: '/icons/icon-192.png', sizes: '192x192', type: 'image/png' },
          { src: '/icons/icon-512.png', sizes: '512x512', type: 'image/png' },
          { src: '/icons/icon-maskable-512.png', sizes: '512x512', type: 'image/png', purpose: 'maskable' },
          { src: '/favicon.svg', sizes: 'any', type: 'image/svg+xml' },
        ],
      },
      workbox: {
        // a new version takes over the open page at once: the app keeps no state the worker could break
        skipWaiting: true,
        clientsClaim: true,
        globPatterns: ['**/*.{js,css,html,svg,png,webmanifest,wasm}'],
        globIgnores: ['ffmpeg/**', ...ON_USE_CHUNKS.map((name) => `assets/${name}*`)],
        // a share link is the app's page with the document in the hash: offline it opens from the cache too
        navigateFallback: '/index.html',
        navigateFallbackDenylist: [/^\/render\.html/],
        maximumFileSizeToCacheInBytes: 8 * 1024 * 1024,
        runtimeCaching: [
          {
            urlPattern: ON_USE,
            handler: 'CacheFirst',
            options: {
              cacheName: 'chaos-on-use',
              cacheableResponse: { statuses: [200] },
              // a module import and the app's own fetch of the same file differ in headers the server varies on
              matchOptions: { ignoreVary: true },
            },
          },
        ],
      },
    }),
  ],
  test: {
    include: ['tests/**/*.test.ts', 'bench/**/*.test.ts'],
    environment: 'node',
    testTimeout: 30000,
    reporters: ['default', ['json', { outputFile: 'test-results/vitest.json' }]],
  },
});
