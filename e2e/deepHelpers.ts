import { expect, type Page } from '@playwright/test';
import { foldPanel, type Pixels } from './appHelpers.ts';
import { callRender, openRenderPage, SEAHORSE } from './renderPageClient.ts';

/** Setup shared by the specs of deep views in the app (coarse passes, reuse, thumbnails). */

/** The seahorse at 1e-12 with a fixed 5000 iterations and smooth coloring: a perturbation view of seconds. */
export const SEAHORSE_DEEP = {
  format: 'chaos',
  version: 1,
  keyframes: [
    {
      fractal: { type: 'mandelbrot', iterations: 5000 },
      render: { method: 'complexPlot', center: SEAHORSE, scale: '1e-12' },
      shader: { type: 'smooth' },
    },
  ],
};

/** Opens the app at `size` (480×320) with the panel folded and shows `doc`; the frame is not waited for. */
export async function showDeepView(
  page: Page,
  doc: unknown = SEAHORSE_DEEP,
  size = { width: 480, height: 320 },
): Promise<void> {
  await page.setViewportSize(size);
  await page.goto('/');
  await foldPanel(page);
  await page.evaluate((d) => window.chaos!.setDocument(d), doc);
}

/**
 * `doc` rendered by the render page, in a tab of its own, at the size of `like`: one pass and a fresh
 * reference (the export path draws no coarse passes and reuses nothing of the app's frames).
 */
export async function renderedApart(
  page: Page,
  doc: object,
  like: Pixels,
  precision = 'perturbation-f64',
): Promise<Pixels> {
  const other = await page.context().newPage();
  await openRenderPage(other);
  const result = await callRender(
    other,
    'rgba',
    { ...doc, settings: { width: like.width, height: like.height } },
    {},
  );
  await other.close();
  if (!result.ok) throw new Error(result.error);
  expect(result.precision).toBe(precision);
  return {
    width: result.width,
    height: result.height,
    data: new Uint8Array(Buffer.from(result.base64, 'base64')),
  };
}
