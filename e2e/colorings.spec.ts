import { expect, test, type Page } from '@playwright/test';
import { parseDocument } from '../src/document/document.ts';
import { colorings, fractals } from '../src/registry/registry.ts';
import { coloringContext, keyframeScene } from '../src/scene/sceneSpec.ts';
import { callRender, float32s, openRenderPage } from './renderPageClient.ts';

/**
 * Every escape fractal × coloring on the GPU: the image is not blank, and every pixel's color equals the
 * coloring's CPU reference applied to the GPU's own raw channels (±2/255; the integer hash bit for bit).
 * 96×64 pixels and 200 iterations keep the whole file to a few seconds of SwiftShader time.
 */
const WIDTH = 96;
const HEIGHT = 64;
const ITERATIONS = 200;

interface Combination {
  readonly name: string;
  readonly doc: unknown;
}

function documentOf(fractal: Record<string, unknown>, shader: Record<string, unknown>): unknown {
  return { settings: { width: WIDTH, height: HEIGHT }, keyframes: [{ fractal, shader }] };
}

const combinations: Combination[] = [];
for (const fractal of fractals.all().filter((f) => f.kind === 'escape')) {
  for (const coloring of colorings.all().filter((c) => c.appliesTo.includes('escape') && c.shader)) {
    const doc = documentOf({ type: fractal.id, iterations: ITERATIONS }, { type: coloring.id });
    if (parseDocument(doc).ok) combinations.push({ name: `${fractal.id} × ${coloring.id}`, doc });
  }
}
// Options that take other branches of a chunk.
for (const [fractal, shader] of [
  ['mandelbrot', { type: 'iterative', inkblot: true }],
  ['julia', { type: 'random', by: 'count', seed: 77 }],
  ['julia', { type: 'random', grayscale: true }],
  ['mandelbrot', { type: 'root', smooth: false, shading: 0.2 }],
  ['julia', { type: 'trichromatic', curve: 'log' }],
] as const) {
  combinations.push({
    name: `${fractal} × ${JSON.stringify(shader)}`,
    doc: documentOf({ type: fractal, iterations: ITERATIONS }, shader),
  });
}

/** The coloring's CPU reference over raw channels `[count, class, nu, trap]`, as RGBA8 rows from the top. */
function referenceImage(doc: unknown, channels: Float32Array): Uint8Array {
  const parsed = parseDocument(doc);
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  const keyframe = parsed.doc.keyframes[0]!;
  const spec = keyframeScene(keyframe, { width: WIDTH, height: HEIGHT });
  const color = spec.coloring.reference!(spec.coloring.schema.parse(keyframe.shader), coloringContext(spec));
  const out = new Uint8Array(WIDTH * HEIGHT * 4);
  for (let j = 0; j < HEIGHT; j++) {
    for (let i = 0; i < WIDTH; i++) {
      const k = (j * WIDTH + i) * 4;
      const rgb = color(
        { count: channels[k]!, cls: channels[k + 1]!, nu: channels[k + 2]!, trap: channels[k + 3]! },
        i,
        j,
      );
      for (let c = 0; c < 3; c++) out[k + c] = Math.round(Math.min(Math.max(rgb[c]!, 0), 1) * 255);
      out[k + 3] = 255;
    }
  }
  return out;
}

// One page for the file: the render page keeps its GL context and program cache between requests.
let page: Page;
test.beforeAll(async ({ browser }) => {
  page = await browser.newPage();
  await openRenderPage(page);
});
test.afterAll(async () => {
  await page.close();
});

test('every escape fractal has every escape coloring to test', () => {
  const escapeFractals = fractals.all().filter((f) => f.kind === 'escape').length;
  expect(escapeFractals).toBeGreaterThanOrEqual(2);
  expect(combinations.length).toBeGreaterThanOrEqual(escapeFractals * 8);
});

for (const { name, doc } of combinations) {
  test(name, async () => {
    const rgba = await callRender(page, 'rgba', doc);
    if (!rgba.ok) throw new Error(rgba.error);
    expect([rgba.width, rgba.height]).toEqual([WIDTH, HEIGHT]);
    const gpu = new Uint8Array(Buffer.from(rgba.base64, 'base64'));
    expect(gpu.length).toBe(WIDTH * HEIGHT * 4);

    // Not blank: several colors, none covering nearly the whole image.
    const histogram = new Map<number, number>();
    for (let k = 0; k < gpu.length; k += 4) {
      const key = (gpu[k]! << 16) | (gpu[k + 1]! << 8) | gpu[k + 2]!;
      histogram.set(key, (histogram.get(key) ?? 0) + 1);
    }
    // Inkblot is two-tone by design; every other coloring shades.
    expect(histogram.size, 'distinct colors').toBeGreaterThanOrEqual(name.includes('inkblot') ? 2 : 4);
    expect(Math.max(...histogram.values()) / (WIDTH * HEIGHT), 'share of the commonest color').toBeLessThan(
      0.95,
    );

    const raw = await callRender(page, 'channels', doc);
    if (!raw.ok) throw new Error(raw.error);
    const channels = float32s(raw.base64);
    expect(channels.some(Number.isNaN), 'NaN in the raw channels').toBe(false);
    const expected = referenceImage(doc, channels);
    const exact = name.includes('random');
    let worst = 0;
    let worstAt = '';
    for (let k = 0; k < gpu.length; k++) {
      const d = Math.abs(gpu[k]! - expected[k]!);
      if (d > worst) {
        worst = d;
        const p = Math.floor(k / 4);
        worstAt = `pixel (${p % WIDTH}, ${Math.floor(p / WIDTH)}) gpu ${[...gpu.subarray(p * 4, p * 4 + 3)]} cpu ${[
          ...expected.subarray(p * 4, p * 4 + 3),
        ]} channels ${[...channels.subarray(p * 4, p * 4 + 4)]}`;
      }
    }
    test.info().annotations.push({ type: 'largest difference (of 255)', description: String(worst) });
    expect(worst, `largest difference GPU vs CPU reference: ${worstAt}`).toBeLessThanOrEqual(exact ? 0 : 2);
  });
}
