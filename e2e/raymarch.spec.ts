import { expect, test } from '@playwright/test';
import { juliabulb, mandelbulb } from '../src/fractals/distance/bulb.ts';
import { kaleidoscopicIFS } from '../src/fractals/distance/kaleidoscopicIFS.ts';
import { mandelbox } from '../src/fractals/distance/mandelbox.ts';
import { mengerSponge } from '../src/fractals/distance/mengerSponge.ts';
import { quaternionJulia } from '../src/fractals/distance/quaternionJulia.ts';
import type { DistanceFractalPlugin } from '../src/plugins/types.ts';
import {
  cameraBasis,
  march,
  marchSettings,
  primaryRay,
  RAY_MISS,
  rayMarchSchema,
} from '../src/renderMethods/rayMarch.ts';
import { callRender, float32s, openRenderPage } from './renderPageClient.ts';

/*
 * 3D scenes through render.html: every distance fractal gives a lit image, and the GPU's raw distances agree
 * with the CPU reference marcher (`march`, double precision) pixel by pixel.
 */

const plugins: DistanceFractalPlugin[] = [
  mandelbulb,
  juliabulb,
  mandelbox,
  quaternionJulia,
  mengerSponge,
  kaleidoscopicIFS,
];

function doc(
  fractal: DistanceFractalPlugin,
  width: number,
  height: number,
  shader: Record<string, unknown> = {},
) {
  return {
    settings: { width, height },
    keyframes: [{ fractal: { type: fractal.id }, shader: { type: 'surface', ...shader } }],
  };
}

test.beforeEach(async ({ page }) => {
  await openRenderPage(page);
});

test('each 3D fractal renders a non-blank, lit image', async ({ page }) => {
  const width = 96;
  const height = 72;
  for (const fractal of plugins) {
    // Plain lighting keeps SwiftShader quick; occlusion and shadows have their own test below.
    const result = await callRender(
      page,
      'rgba',
      doc(fractal, width, height, { ambientOcclusion: 0, shadows: false }),
    );
    if (!result.ok) throw new Error(`${fractal.id}: ${result.error}`);
    const rgba = Buffer.from(result.base64, 'base64');
    const background = [rgba[0]!, rgba[1]!, rgba[2]!];
    let surface = 0;
    const lum: number[] = [];
    for (let p = 0; p < width * height; p++) {
      const [r, g, b] = [rgba[4 * p]!, rgba[4 * p + 1]!, rgba[4 * p + 2]!];
      // The corner is sky; the sky is a vertical gradient, so compare against this row's left pixel.
      const row = Math.floor(p / width) * width * 4;
      const sky = [rgba[row]!, rgba[row + 1]!, rgba[row + 2]!];
      if (Math.abs(r - sky[0]!) + Math.abs(g - sky[1]!) + Math.abs(b - sky[2]!) > 12) {
        surface++;
        lum.push(0.2126 * r + 0.7152 * g + 0.0722 * b);
      }
    }
    expect(background, fractal.id).not.toEqual([0, 0, 0, 0]);
    const fraction = surface / (width * height);
    expect(fraction, `${fractal.id} covers part of the image`).toBeGreaterThan(0.05);
    expect(fraction, `${fractal.id} leaves sky`).toBeLessThan(0.95);
    // Lit, not flat: the surface spans a range of brightness.
    const sorted = lum.sort((a, b) => a - b);
    const spread = sorted[Math.floor(sorted.length * 0.9)]! - sorted[Math.floor(sorted.length * 0.1)]!;
    expect(spread, `${fractal.id} shading spread`).toBeGreaterThan(25);
  }
});

test('occlusion, shadows and fog compile and change the image', async ({ page }) => {
  const width = 64;
  const height = 48;
  const plain = await callRender(
    page,
    'rgba',
    doc(mandelbox, width, height, { ambientOcclusion: 0, shadows: false }),
  );
  const full = await callRender(
    page,
    'rgba',
    doc(mandelbox, width, height, { ambientOcclusion: 0.8, shadows: true, fog: 0.05 }),
  );
  if (!plain.ok || !full.ok) throw new Error(JSON.stringify([plain, full]));
  const a = Buffer.from(plain.base64, 'base64');
  const b = Buffer.from(full.base64, 'base64');
  let differ = 0;
  for (let k = 0; k < a.length; k += 4) if (Math.abs(a[k]! - b[k]!) > 8) differ++;
  expect(differ / (width * height)).toBeGreaterThan(0.05);
});

for (const fractal of [mandelbulb, mandelbox] as DistanceFractalPlugin[]) {
  test(`raw distances of a 96×72 ${fractal.id} agree with the CPU reference marcher`, async ({ page }) => {
    const width = 96;
    const height = 72;
    const result = await callRender(page, 'channels', doc(fractal, width, height));
    if (!result.ok) throw new Error(result.error);
    const channels = float32s(result.base64);
    expect(channels.length).toBe(width * height * 4);

    const params = fractal.schema.parse({ type: fractal.id });
    const render = rayMarchSchema.parse(fractal.defaultRender);
    const basis = cameraBasis(render.camera);
    const settings = marchSettings(render, { width, height }, fractal.bound(params));
    const de = fractal.distance(params);
    let agree = 0;
    let hits = 0;
    let close = 0;
    let cpuHits = 0;
    for (let j = 0; j < height; j++) {
      for (let i = 0; i < width; i++) {
        const k = 4 * (j * width + i);
        const gpu = { distance: channels[k]!, steps: channels[k + 1]!, status: channels[k + 2]! };
        const cpu = march(de, basis.position, primaryRay(basis, { width, height }, i, j), settings);
        expect(Number.isNaN(gpu.distance)).toBe(false);
        const gpuHit = gpu.status !== RAY_MISS;
        const cpuHit = cpu.status !== RAY_MISS;
        if (cpuHit) cpuHits++;
        if (gpuHit === cpuHit) agree++;
        if (gpuHit && cpuHit) {
          hits++;
          if (Math.abs(gpu.distance - cpu.distance) <= 0.01 * cpu.distance) close++;
        }
      }
    }
    const pixels = width * height;
    console.log(
      `${fractal.id}: hit/miss agree ${((100 * agree) / pixels).toFixed(2)} %, distance within 1 % on ${((100 * close) / hits).toFixed(2)} % of ${hits} hits`,
    );
    expect(cpuHits / pixels).toBeGreaterThan(0.1);
    expect(agree / pixels).toBeGreaterThanOrEqual(0.99);
    expect(close / hits).toBeGreaterThanOrEqual(0.99);
  });
}
