import { expect, test } from '@playwright/test';
import { canvasPixels, differingFraction, distinctColors, waitRendered } from './appHelpers.ts';
import { renderedApart, SEAHORSE_DEEP, showDeepView } from './deepHelpers.ts';
import { PROGRESS_MS } from '../src/ui/statusBar.ts';

/**
 * A deep view on screen fills in coarse to fine: a coarse image (one pixel per 16×16 block, then 8×8, …) is
 * on the canvas while the frame still renders, and the finished frame is the one a one-pass render gives;
 * with GPU deltas, a first look at one pixel per 16×16 block, then the frame.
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

test('a GPU-delta frame shows a coarse first look before it is done, and finishes as a one-pass render', async ({
  page,
}) => {
  test.setTimeout(240_000);
  const state = page.locator('.status-bar [data-field="state"]');
  // forced float32 deltas on the GPU (auto takes double deltas on a software rasterizer)
  const [keyframe] = SEAHORSE_DEEP.keyframes;
  const doc = {
    ...SEAHORSE_DEEP,
    keyframes: [
      {
        ...keyframe,
        fractal: { type: 'mandelbrot', iterations: 800 },
        render: { ...keyframe!.render, scale: '1e-6', precision: 'perturbation' },
      },
    ],
  };
  // a small view: the software rasterizer iterates the GPU deltas slowly
  await showDeepView(page, doc, { width: 320, height: 240 });
  // the frame's own pass has started: the first look (one pixel a 16×16 block) has been drawn
  await expect(state).toHaveText('rendering pass 2/2', { timeout: 120_000 });
  const coarse = await canvasPixels(page);
  await expect(state).toHaveText('rendering pass 2/2');
  expect(distinctColors(coarse)).toBeGreaterThan(20);

  await waitRendered(page);
  await expect(state).toHaveText('done');
  const final = await canvasPixels(page);
  expect(final.width).toBe(coarse.width);
  expect(differingFraction(coarse, final)).toBeGreaterThan(0.05);
  expect(differingFraction(final, await renderedApart(page, doc, final, 'perturbation'), 0)).toBe(0);
});

/** What the status bar's observer logs of a change: its time, and the value or whether the text stayed. */
interface StatusChange {
  readonly at: number;
  readonly kind: 'value' | 'state' | 'text';
  readonly value?: string | null;
  readonly same?: boolean;
}

/**
 * Each change of the page is a frame the compositor draws whole (on a software GPU, on the cores the render
 * uses): the status bar moves its progress bar at most once per `PROGRESS_MS` between a render's start and
 * end, and never writes a field's own text again.
 */
test('a deep render moves the progress bar at a paced rate and rewrites no status field', async ({
  page,
}) => {
  // large enough for seconds of rendering: several paced moves
  await showDeepView(page, SEAHORSE_DEEP, { width: 960, height: 540 });
  await waitRendered(page);
  const other = {
    ...SEAHORSE_DEEP,
    keyframes: [
      { ...SEAHORSE_DEEP.keyframes[0]!, render: { ...SEAHORSE_DEEP.keyframes[0]!.render, scale: '2e-12' } },
    ],
  };
  await page.evaluate(() => {
    const bar = document.querySelector('.status-bar')!;
    const log: StatusChange[] = [];
    (window as unknown as { statusLog: StatusChange[] }).statusLog = log;
    new MutationObserver((records) => {
      const at = performance.now();
      for (const r of records) {
        if (r.type === 'attributes' && r.attributeName === 'value')
          log.push({ at, kind: 'value', value: (r.target as Element).getAttribute('value') });
        else if (r.type === 'attributes' && r.attributeName === 'data-state')
          log.push({ at, kind: 'state', value: (r.target as Element).getAttribute('data-state') });
        else if (r.type === 'childList' && r.target.parentElement?.closest('.status-notices') === null)
          log.push({
            at,
            kind: 'text',
            same:
              [...r.removedNodes].map((n) => n.textContent).join('') ===
              [...r.addedNodes].map((n) => n.textContent).join(''),
          });
      }
    }).observe(bar, { subtree: true, childList: true, attributes: true, attributeOldValue: true });
  });
  await page.evaluate((d) => window.chaos!.setDocument(d), other);
  await waitRendered(page);
  const log = await page.evaluate(() => (window as unknown as { statusLog: StatusChange[] }).statusLog);
  const started = log.find((e) => e.kind === 'state' && e.value === 'rendering');
  const ended = log.findLast((e) => e.kind === 'state' && e.value === 'done');
  expect([started?.value, ended?.value]).toEqual(['rendering', 'done']);
  // the moves between the start's and the end's, each shown when its interval ended
  const moves = log.filter((e) => e.kind === 'value' && e.at > started!.at && e.at < ended!.at);
  expect(moves.length).toBeGreaterThanOrEqual(2);
  // an observer sees a move at the end of the task that made it, which a busy page delays by a part of
  // the interval (unpaced, moves came a few milliseconds apart)
  for (let k = 1; k < moves.length; k++)
    expect(moves[k]!.at - moves[k - 1]!.at).toBeGreaterThanOrEqual(PROGRESS_MS / 2);
  expect(log.filter((e) => e.kind === 'text' && e.same)).toEqual([]);
});
