/**
 * Drawing benchmark (issue 5): line fractals drawn by the Canvas2D renderer in Chromium at 1280×720 — a
 * million-fold zoom into the Koch snowflake and three-branch trees of depth 16. Writes bench/results.md's
 * `draw` section. The page loads the modules from a Vite dev server, so it measures the same code the app runs.
 */
import { chromium } from '@playwright/test';
import { createServer } from 'vite';
import { chromiumLaunchOptions } from '../cli/browser.ts';
import { writeSection } from './results.ts';
import { median } from './stats.ts';

type CanvasModule = typeof import('../src/renderers/canvas2d/index.ts');
type SceneModule = typeof import('../src/scene/sceneSpec.ts');
type SchemaModule = typeof import('../src/document/schema.ts');

// Served by the dev server as the app's own modules.
const MODULES = [
  '/src/renderers/canvas2d/index.ts',
  '/src/scene/sceneSpec.ts',
  '/src/document/schema.ts',
] as const;
const WIDTH = 1280;
const HEIGHT = 720;
const REPEATS = 7;
const TARGET_MS = 50;

interface Case {
  readonly name: string;
  readonly keyframe: Record<string, unknown>;
}

const cases: Case[] = [
  {
    name: 'Koch snowflake, 10⁶× zoom at its top vertex',
    keyframe: {
      fractal: { type: 'koch' },
      render: { method: 'draw', center: ['0', '1.15'], scale: '2.5e-6' },
    },
  },
  {
    // A third of the way along the first edge: a point every generation keeps.
    name: 'Koch snowflake, 10⁶× zoom on an edge point, rotated',
    keyframe: {
      fractal: { type: 'koch' },
      render: {
        method: 'draw',
        center: [String((1.15 * Math.sqrt(3)) / 6), '0.575'],
        scale: '2.5e-6',
        rotation: 0.7,
      },
    },
  },
  {
    name: 'tree: 3 branches at 120°, ratio 0.5 (Sierpiński preset), depth 16',
    keyframe: {
      fractal: {
        type: 'tree',
        branches: 3,
        angle: (2 * Math.PI) / 3,
        ratio: 0.5,
        base: [0, -0.36],
        length: 0.72,
        trunk: false,
        width: 0,
        depth: 16,
      },
    },
  },
  {
    name: 'tree: 3 branches at ±0.5 rad, ratio 0.5, tapered width, depth 16',
    keyframe: { fractal: { type: 'tree', branches: 3, angle: 0.5, ratio: 0.5, length: 0.8, depth: 16 } },
  },
];

interface Timing {
  readonly draw: number[];
  readonly pixels: number[];
  readonly primitives: number;
}

async function main(): Promise<void> {
  const server = await createServer({
    logLevel: 'error',
    server: { port: 4195, strictPort: false, host: '127.0.0.1' },
  });
  await server.listen();
  const url = server.resolvedUrls?.local[0] ?? 'http://127.0.0.1:4195/';
  const browser = await chromium.launch(chromiumLaunchOptions());
  try {
    const page = await browser.newPage({ viewport: { width: WIDTH, height: HEIGHT } });
    await page.goto(url + 'render.html');
    const results: Timing[] = [];
    for (const c of cases) {
      const timing = await page.evaluate(
        async ({ keyframe, width, height, repeats, modules }) => {
          const [{ renderDrawing, sceneDrawing }, { keyframeScene }, { keyframeSchema }] = await Promise.all([
            import(/* @vite-ignore */ modules[0]) as Promise<CanvasModule>,
            import(/* @vite-ignore */ modules[1]) as Promise<SceneModule>,
            import(/* @vite-ignore */ modules[2]) as Promise<SchemaModule>,
          ]);
          const canvas = document.createElement('canvas');
          document.body.append(canvas);
          const spec = keyframeScene(keyframeSchema.parse(keyframe), { width, height });
          const ctx = canvas.getContext('2d', { alpha: false })!;
          const draw: number[] = [];
          const pixels: number[] = [];
          for (let i = -2; i < repeats; i++) {
            const start = performance.now();
            const { ms } = await renderDrawing(spec, canvas);
            // Reading a pixel back waits until the canvas has actually rasterized the paths.
            ctx.getImageData(0, 0, 1, 1);
            const total = performance.now() - start;
            if (i >= 0) {
              draw.push(ms);
              pixels.push(total);
            }
          }
          const counts = sceneDrawing(spec).counts;
          canvas.remove();
          return {
            draw,
            pixels,
            primitives: counts.segments + counts.polygons + counts.circles + counts.dots,
          };
        },
        { keyframe: c.keyframe, width: WIDTH, height: HEIGHT, repeats: REPEATS, modules: MODULES },
      );
      results.push(timing);
      console.log(c.name, JSON.stringify(timing));
    }
    const rows = cases.map((c, i) => {
      const t = results[i]!;
      const total = median(t.pixels);
      return `| ${c.name} | ${t.primitives.toLocaleString('en')} | ${median(t.draw).toFixed(1)} ms | ${total.toFixed(1)} ms | ${total <= TARGET_MS ? 'yes' : 'no'} |`;
    });
    const markdown = [
      '## Line fractals on Canvas2D (issue 5)',
      '',
      `Run ${new Date().toISOString()}, Chromium (${browser.version()}), ${WIDTH}×${HEIGHT}, median of ${REPEATS} draws after two warm-ups. ` +
        '"geometry + draw calls" is `renderDrawing` (recursion, culling, batching, canvas calls); "until pixels" adds a ' +
        '1-pixel read-back, which waits for the canvas to rasterize. Target: ≤ 50 ms.',
      '',
      '| scene | primitives drawn | geometry + draw calls | until pixels | ≤ 50 ms |',
      '|---|---|---|---|---|',
      ...rows,
    ].join('\n');
    writeSection(new URL('./results.md', import.meta.url).pathname, 'draw', markdown);
  } finally {
    await browser.close();
    await server.close();
  }
}

await main();
