import { expect, test } from '@playwright/test';
import { canvasPixels, differingFraction, distinctColors, waitRendered } from './appHelpers.ts';
import { renderedApart, SEAHORSE_DEEP, showDeepView } from './deepHelpers.ts';

/**
 * A deep view on screen fills in coarse to fine: a coarse image (one pixel per 16×16 block, then 8×8, …) is
 * on the canvas while the frame still renders, and the finished frame is the one a one-pass render gives.
 */
test('a deep frame shows a coarse image before it is done, and finishes as a one-pass render', async ({
  page,
}) => {
  const state = page.locator('.status-bar [data-field="state"]');
  await showDeepView(page);
  // a pass after the first has started: the first pass's coarse image has been drawn
  await expect(state).toHaveText(/^rendering pass [2-5]\/5$/, { timeout: 60_000 });
  const coarse = await canvasPixels(page);
  // still rendering after the read: the picture read was a coarse one, not the finished frame
  await expect(state).toHaveText(/^rendering pass [2-5]\/5$/);
  expect(distinctColors(coarse)).toBeGreaterThan(20);

  await waitRendered(page);
  await expect(state).toHaveText('done');
  const final = await canvasPixels(page);
  expect(final.width).toBe(coarse.width);
  // the refinement changed the picture: the coarse blocks were replaced by pixels of their own
  expect(differingFraction(coarse, final)).toBeGreaterThan(0.05);

  // the same view at the same size in one pass
  expect(differingFraction(final, await renderedApart(page, SEAHORSE_DEEP, final), 0)).toBe(0);
});
