import { expect, test } from '@playwright/test';
import { shareUrl, waitRendered } from './appHelpers.ts';
import { SEAHORSE } from './renderPageClient.ts';
import { readMainThread, recordMainThread } from '../tests/support/mainThread.ts';

/**
 * A deep view opened from a share link keeps the page's main thread free while it renders: the orbit,
 * the tables, the passes and the coloring leave no task longer than LONGEST_TASK_MS, and its first coarse
 * image is on the canvas before the frame is done.
 */

/**
 * The longest task allowed between the renderer's start and the finished frame. On a software GPU with two
 * loaded cores a short slice of work is often stretched by the workers' iterations beside it: the bound is
 * what holds there (`npm run bench:deepfirst` lists the tasks at screen size), not the 50 ms a free core gives.
 */
const LONGEST_TASK_MS = 200;

const LINK = {
  keyframes: [
    {
      fractal: { type: 'mandelbrot' },
      render: { method: 'complexPlot', center: SEAHORSE, scale: '1e-14' },
      shader: { type: 'smooth' },
    },
  ],
};

test('a deep view from a link shows a coarse image first and holds the main thread for no long task', async ({
  page,
}) => {
  await page.setViewportSize({ width: 480, height: 320 });
  await recordMainThread(page);
  await page.goto(shareUrl(LINK));
  await waitRendered(page);
  const thread = await readMainThread(page);
  const named = (name: string) => thread.timings.filter((t) => t.name === name);
  const [coarse] = named('chaos:deep-coarse');
  const [full] = named('chaos:full');
  const [renderer] = named('chaos:renderer-ready');
  // a coarse image was colored on the canvas, by the renderer the frame waited for
  expect(renderer?.start).toBeLessThan(coarse?.start ?? -Infinity);
  expect(full?.duration).toBeGreaterThan(0);
  const frameEnd = full!.start + full!.duration;
  // the order: the first coarse image is up while the finest pass still runs, and before the frame is done
  const passes = named('chaos:deep-pass');
  const passNumbers = passes.map((t) => (t.detail as { pass: number }).pass);
  expect(passNumbers).toContain(5);
  const finest = passes[passNumbers.indexOf(5)];
  expect(coarse!.start).toBeLessThan(finest!.start + finest!.duration);
  expect(coarse!.start).toBeLessThan(frameEnd);

  // the render: from its scene (the probe of its limit done, beside which the page starts and the renderer
  // is made, the WebGL context one synchronous call of the browser's, seconds long on a software GPU) to
  // the frame's end
  const [probe] = named('chaos:limit-probe');
  expect(probe?.duration).toBeGreaterThan(0);
  const renderStart = Math.max(renderer!.start, probe!.start + probe!.duration);
  const during = <T extends { start: number }>(entries: readonly T[]) =>
    entries.filter((t) => t.start >= renderStart && t.start < frameEnd);
  const durations = during(thread.tasks)
    .map((t) => Math.round(t.duration))
    .sort((a, b) => b - a);
  const gaps = during(thread.gaps).map((g) => Math.round(g.duration));
  test.info().annotations.push({ type: 'long tasks (ms)', description: durations.join(', ') || 'none' });
  console.log(
    `long tasks during the render (ms): ${durations.join(', ') || 'none'}; ` +
      `longest frame gap ${Math.max(0, ...gaps)} ms`,
  );
  expect(Math.max(0, ...durations), `long tasks: ${durations.join(', ')}`).toBeLessThanOrEqual(
    LONGEST_TASK_MS,
  );
});
