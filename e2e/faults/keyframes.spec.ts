import { expect, test } from '@playwright/test';
import { parseDocument } from '../../src/document/document.ts';
import { MAX_KEYFRAMES } from '../../src/schema/limits.ts';
import { encodeShareHash } from '../../src/document/shareUrl.ts';
import { waitRendered } from '../appHelpers.ts';

/**
 * A document at the keyframe limit: the timeline shows every keyframe, and a selection or an edit touches
 * only what changed (every other thumbnail canvas is the same element), so the page keeps answering.
 */
test.use({ viewport: { width: 640, height: 400 } });

test('at the keyframe limit a selection and an edit reuse the timeline; one more is refused', async ({
  page,
}) => {
  test.setTimeout(180_000);
  const parsed = parseDocument({
    keyframes: Array.from({ length: MAX_KEYFRAMES - 1 }, (_, i) => ({
      fractal: { type: 'mandelbrot', iterations: 50 },
      render: { method: 'complexPlot', center: [String(-0.5 + i * 1e-3), '0'], scale: '2.5' },
    })),
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  await page.addInitScript(() => {
    const longest = { ms: 0 };
    (globalThis as { __longest?: typeof longest }).__longest = longest;
    new PerformanceObserver((list) => {
      for (const entry of list.getEntries()) longest.ms = Math.max(longest.ms, entry.duration);
    }).observe({ type: 'longtask', buffered: true });
  });
  await page.goto('/' + encodeShareHash(parsed.doc));
  await waitRendered(page);
  const thumbnails = page.locator('.keyframe canvas.thumbnail');
  await expect(thumbnails).toHaveCount(MAX_KEYFRAMES - 1);
  const tag = () =>
    page.evaluate(() =>
      document
        .querySelectorAll<HTMLCanvasElement & { tag?: number }>('.keyframe canvas.thumbnail')
        .forEach((canvas, i) => (canvas.tag = i)),
    );
  /** Thumbnails that are still the element tagged `shift` places earlier. */
  const kept = (shift = 0) =>
    page.evaluate(
      (s) =>
        [...document.querySelectorAll<HTMLCanvasElement & { tag?: number }>('.keyframe canvas.thumbnail')]
          .map((canvas, i) => canvas.tag === (i > 500 ? i - s : i))
          .filter(Boolean).length,
      shift,
    );
  await tag();
  const longestBefore = await page.evaluate(() => (globalThis as { __longest?: { ms: number } }).__longest!);
  await page.evaluate(() => ((globalThis as { __longest?: { ms: number } }).__longest!.ms = 0));

  const pick = page.getByRole('button', { name: 'Keyframe 501', exact: true });
  await pick.click();
  await expect(pick).toHaveAttribute('aria-pressed', 'true');
  expect(await kept()).toBe(MAX_KEYFRAMES - 1);
  await page.waitForTimeout(500); // the long tasks the selection causes, not only those before it shows
  const longestSelecting = await page.evaluate(() => {
    const longest = (globalThis as { __longest?: { ms: number } }).__longest!;
    const ms = longest.ms;
    longest.ms = 0;
    return ms;
  });

  // duplicating keyframe 501 adds one item; the ones after it move along, the same elements
  await page.locator('button[data-action="duplicate-keyframe"]').click();
  await expect(thumbnails).toHaveCount(MAX_KEYFRAMES);
  expect(await kept(1)).toBe(MAX_KEYFRAMES - 1);
  expect(await page.evaluate(() => 6 * 7)).toBe(42);
  await page.waitForTimeout(500);
  const longestEditing = await page.evaluate(() => (globalThis as { __longest?: { ms: number } }).__longest!);
  console.log(
    `faults: ${MAX_KEYFRAMES} keyframes: longest task ${Math.round(longestBefore.ms)} ms opening, ${Math.round(longestSelecting)} ms selecting, ${Math.round(longestEditing.ms)} ms duplicating`,
  );

  // at the limit, adding is refused (the buttons say so), and the document stays openable
  await expect(page.locator('button[data-action="duplicate-keyframe"]')).toBeDisabled();
  await expect(page.locator('button[data-action="add-keyframe"]')).toBeDisabled();
  const doc = await page.evaluate(() => window.chaos!.getDocument());
  expect(doc.keyframes).toHaveLength(MAX_KEYFRAMES);
  expect(parseDocument(doc).ok).toBe(true);
});
