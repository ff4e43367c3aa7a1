import { expect, test } from '@playwright/test';
import { canvasPixels, distinctColors, MAIN, waitRendered } from './appHelpers.ts';

test.use({ viewport: { width: 640, height: 400 } });

test('opens to a rendered default scene with the status bar filled in', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const start = Date.now();
  await page.goto('/');
  await expect(page.locator(MAIN)).toHaveAttribute('data-render-state', /rendering|done/);
  const { ms } = await waitRendered(page);
  const firstFrame = await page.evaluate(() => performance.getEntriesByName('chaos:first-frame')[0]?.startTime ?? -1);
  // timings are reported, not asserted (software rendering on a shared machine)
  console.log(`first frame ${firstFrame.toFixed(0)} ms after navigation; full frame draw ${ms.toFixed(0)} ms; test ${Date.now() - start} ms`);
  await expect(page.locator(MAIN)).toHaveAttribute('data-render-state', 'done');
  const img = await canvasPixels(page);
  expect(img.width).toBe(640);
  expect(img.height).toBe(400);
  expect(distinctColors(img)).toBeGreaterThan(50);
  await expect(page.locator('.status-bar [data-field="precision"]')).toHaveText('precision: float32');
  await expect(page.locator('.status-bar [data-field="time"]')).toHaveText(/\d+ ms/);
  expect(errors).toEqual([]);
});
