import { expect, test } from '@playwright/test';
import { canvasPixels, differingFraction, MAIN, waitRendered } from './appHelpers.ts';
import { renderedApart, showDeepView } from './deepHelpers.ts';
import { SEAHORSE } from './renderPageClient.ts';

/**
 * A pan by part of a screen iterates against the last frame's reference orbit and tables (a reference off
 * the new center); the frame it gives is the one a fresh render of the new view gives, up to the roundings
 * of another reference.
 */
test('a deep view panned by part of a screen is the fresh render of the new view', async ({ page }) => {
  test.setTimeout(240_000);
  await showDeepView(page);
  await waitRendered(page);
  const box = (await page.locator(MAIN).boundingBox())!;
  const from = { x: box.x + box.width / 2, y: box.y + box.height / 2 };
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move(from.x + 60, from.y + 25, { steps: 4 });
  await page.mouse.up();
  await waitRendered(page);
  const panned = await page.evaluate(() => window.chaos!.getDocument());
  const render = panned.keyframes[0]!.render;
  expect('center' in render ? render.center : undefined).not.toEqual(SEAHORSE);
  const final = await canvasPixels(page);

  const image = await renderedApart(page, panned, final);
  // Another reference rounds differently: the smooth channel's last bits, and the counts of a few pixels
  // whose backward error lies within the limit, differ; a misplaced reference moves the whole picture.
  expect(differingFraction(final, image, 8)).toBeLessThan(0.02);
  expect(differingFraction(final, image, 32)).toBeLessThan(0.002);
});
