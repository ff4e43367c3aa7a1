import { expect, test, type Page } from '@playwright/test';
import {
  canvasPixels,
  differingFraction,
  distinctColors,
  shareUrl,
  waitRendered,
  type Pixels,
} from './appHelpers.ts';
import { SEAHORSE_DEEP, showDeepView } from './deepHelpers.ts';

async function thumbnailPixels(page: Page): Promise<Pixels> {
  const out = await page.evaluate(() => {
    const source = document.querySelector<HTMLCanvasElement>('canvas.thumbnail')!;
    const bytes = source.getContext('2d')!.getImageData(0, 0, source.width, source.height).data;
    return { width: source.width, height: source.height, data: Array.from(bytes) };
  });
  return { width: out.width, height: out.height, data: new Uint8Array(out.data) };
}

/** A deep keyframe's thumbnail is its finished frame, downscaled, not a render of its own. */
test('a deep keyframe’s thumbnail is its finished frame, downscaled', async ({ page }) => {
  test.setTimeout(180_000);
  await showDeepView(page);
  await waitRendered(page);
  await expect
    .poll(async () => distinctColors(await thumbnailPixels(page)), { timeout: 30_000 })
    .toBeGreaterThan(20);
  const thumb = await thumbnailPixels(page);
  const frame = await canvasPixels(page);
  // the panel folded, the view's center is the canvas's: the widest window of the thumbnail's shape there
  const expected = boxDownscale(frame, thumb.width, thumb.height, 0);
  // the same window moved down as far as the canvas allows: another picture
  const beside = boxDownscale(frame, thumb.width, thumb.height, 1);
  // the browser's filter is not a box average: the last levels of a color differ
  expect(differingFraction(thumb, expected, 4)).toBeLessThan(0.2);
  expect(differingFraction(thumb, beside, 4)).toBeGreaterThan(0.25);
});

/** With the WebGPU backend (its frames presented on the 2D canvas), the thumbnail is the finished frame too. */
test('a deep keyframe’s thumbnail on WebGPU is its finished frame, downscaled', async ({ page }) => {
  test.setTimeout(240_000);
  await showDeepView(page, { ...SEAHORSE_DEEP, settings: { backend: 'webgpu' } });
  await waitRendered(page);
  await expect(page.locator('.status-bar [data-field="backend"]')).toHaveText('backend: webgpu');
  await expect
    .poll(async () => distinctColors(await thumbnailPixels(page)), { timeout: 30_000 })
    .toBeGreaterThan(20);
  const thumb = await thumbnailPixels(page);
  const frame = await canvasPixels(page);
  expect(differingFraction(thumb, boxDownscale(frame, thumb.width, thumb.height, 0), 4)).toBeLessThan(0.2);
  expect(differingFraction(thumb, boxDownscale(frame, thumb.width, thumb.height, 1), 4)).toBeGreaterThan(
    0.25,
  );
});

/** The app showing `keyframe` with `backend`; the scripts it loads are collected in the array returned. */
async function showWith(page: Page, keyframe: object, backend: string): Promise<string[]> {
  const loaded: string[] = [];
  page.on('request', (request) => {
    if (/\.(js|ts)(\?|$)/.test(request.url())) loaded.push(new URL(request.url()).pathname);
  });
  await page.goto(shareUrl({ format: 'chaos', version: 1, settings: { backend }, keyframes: [keyframe] }));
  await waitRendered(page);
  await expect(page.locator('.status-bar [data-field="backend"]')).toHaveText(`backend: ${backend}`);
  await expect
    .poll(async () => distinctColors(await thumbnailPixels(page)), { timeout: 30_000 })
    .toBeGreaterThan(20);
  return loaded;
}

/** A deep view opened from a link on WebGPU is made ready beside its limit probe without WebGL2. */
test('a deep view opened on WebGPU loads no WebGL2 module', async ({ page }) => {
  test.setTimeout(240_000);
  await page.setViewportSize({ width: 480, height: 320 });
  const loaded = await showWith(page, SEAHORSE_DEEP.keyframes[0]!, 'webgpu');
  expect(loaded.some((u) => /gpuRenderer/.test(u))).toBe(true);
  expect(loaded.filter((u) => /glRenderer|three/.test(u))).toEqual([]);
});

/**
 * A shallow keyframe's thumbnail is rendered small by the backend the document asks for: on WebGPU by the
 * WebGPU renderer (no WebGL2 module loads), the picture WebGL2 draws for it within 2/255.
 */
test('a keyframe’s thumbnail on WebGPU is drawn by WebGPU, without loading WebGL2', async ({
  page,
  context,
}) => {
  test.setTimeout(180_000);
  const keyframe = { fractal: { type: 'julia', iterations: 120 }, shader: { type: 'smooth' } };
  const loaded = await showWith(page, keyframe, 'webgpu');
  expect(loaded.some((u) => /gpuRenderer/.test(u))).toBe(true);
  expect(loaded.filter((u) => /glRenderer|three/.test(u))).toEqual([]);
  const thumb = await thumbnailPixels(page);
  const other = await context.newPage();
  const loadedGl = await showWith(other, keyframe, 'webgl2');
  expect(loadedGl.filter((u) => /gpuRenderer/.test(u))).toEqual([]);
  const gl = await thumbnailPixels(other);
  expect(differingFraction(thumb, gl, 2)).toBeLessThan(0.001);
});

/**
 * The window of `width`:`height` shape as large as fits, box-averaged: centered (`down` 0) or at the bottom
 * (`down` 1).
 */
function boxDownscale(img: Pixels, width: number, height: number, down: 0 | 1): Pixels {
  const w = Math.min(img.width, (img.height * width) / height);
  const h = (w * height) / width;
  const left = (img.width - w) / 2;
  const top = ((img.height - h) / 2) * (1 + down);
  const data = new Uint8Array(width * height * 4);
  for (let j = 0; j < height; j++) {
    for (let i = 0; i < width; i++) {
      const sum = [0, 0, 0, 0];
      let n = 0;
      for (let y = Math.floor(top + (j * h) / height); y < Math.floor(top + ((j + 1) * h) / height); y++) {
        for (let x = Math.floor(left + (i * w) / width); x < Math.floor(left + ((i + 1) * w) / width); x++) {
          for (let c = 0; c < 4; c++) sum[c]! += img.data[(y * img.width + x) * 4 + c]!;
          n++;
        }
      }
      for (let c = 0; c < 4; c++) data[(j * width + i) * 4 + c] = Math.round(sum[c]! / Math.max(1, n));
    }
  }
  return { width, height, data };
}
