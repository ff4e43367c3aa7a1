import { expect, test, type Page } from '@playwright/test';
import { readFile } from 'node:fs/promises';
import { sample } from '../src/document/animation/timeline.ts';
import { parseDocument } from '../src/document/document.ts';
import type { ChaosDocument } from '../src/document/schema.ts';
import { previewSize } from '../src/ui/playback.ts';
import { canvasPixels, differingFraction, distinctColors, waitRendered } from './appHelpers.ts';
import { callRender, openRenderPage } from './renderPageClient.ts';
import { decodeFrames, demux, exportVideo, meanDifference, videoBytes } from './videoClient.ts';

/**
 * The animation in the app: playback in `[data-slot="playback"]` advances through the frames and scrubbing
 * shows `sample(doc, t)`; "Export video" downloads the clip with a progress bar, and Cancel stops it.
 */

/**
 * `cycle`: the palette cycles instead of fitting the view. A fitted palette follows the frames around the one
 * shown (`scene/frameLevels.ts`), as the video's does, so no still has a frame's colors but the first and last.
 */
function animation(width: number, height: number, framesPerKeyframe: number, cycle = false): ChaosDocument {
  const shader = cycle ? { shader: { type: 'smooth', fit: 'cycle' } } : {};
  const parsed = parseDocument({
    settings: { width, height, fps: 10, framesPerKeyframe },
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: 150 },
        render: { center: ['-0.5', '0'], scale: '2.5' },
        ...shader,
      },
      {
        fractal: { type: 'mandelbrot', iterations: 150 },
        render: { center: ['-0.7453', '0.1127'], scale: '0.05', rotation: 0.5 },
        ...shader,
      },
    ],
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return parsed.doc;
}

async function openApp(page: Page, doc: ChaosDocument): Promise<void> {
  await page.goto('/');
  await waitRendered(page);
  await page.evaluate((d) => window.chaos!.setDocument(d), doc as unknown);
  await waitRendered(page);
}

/** What render.html draws for `sample(doc, t)` at the playback's preview size. */
async function sampledPixels(page: Page, doc: ChaosDocument, t: number) {
  const size = previewSize(doc);
  const render = await page.context().newPage();
  await openRenderPage(render);
  const result = await callRender(render, 'rgba', {
    settings: { width: size.width, height: size.height },
    keyframes: [sample(doc, t)],
  });
  await render.close();
  if (!result.ok) throw new Error(result.error);
  return { ...size, data: new Uint8Array(Buffer.from(result.base64, 'base64')) };
}

const label = (page: Page) => page.locator('[data-slot="playback"] .chaos-playback output');

/** Drags the animation's time slider to `t` seconds: its `input` events, without the `change` of a release. */
async function scrubTo(page: Page, t: number): Promise<void> {
  await page.getByRole('slider', { name: 'Animation time' }).evaluate((input: HTMLInputElement, to) => {
    input.value = String(to);
    input.dispatchEvent(new Event('input', { bubbles: true }));
  }, t);
}

test.describe('playback', () => {
  test('play advances through the frames to the last one, which is the last keyframe', async ({ page }) => {
    const doc = animation(320, 240, 10);
    await openApp(page, doc);
    const root = page.locator('[data-slot="playback"] .chaos-playback');
    await expect(label(page)).toHaveText('0.0 s / 1.0 s · frame 1/11');
    await page.getByRole('button', { name: 'Play animation' }).click();
    // Playing, then stopped at the end by itself with the last frame shown.
    await expect(root).toHaveAttribute('data-playback', 'paused');
    await expect(label(page)).toHaveText('1.0 s / 1.0 s · frame 11/11');
    await expect(page.getByRole('button', { name: 'Play animation' })).toBeVisible();
    const expected = await sampledPixels(page, doc, 1);
    // the label moves on at once; the last frame may still be queued behind the one being drawn
    const shownNow = async () => {
      await waitRendered(page);
      return canvasPixels(page);
    };
    await expect.poll(async () => differingFraction(await shownNow(), expected)).toBeLessThan(0.02);
    const shown = await shownNow();
    expect([shown.width, shown.height]).toEqual([expected.width, expected.height]);
    expect(distinctColors(shown)).toBeGreaterThan(50);
  });

  test('scrub shows the sampled frame at reduced size; releasing returns to the keyframe', async ({
    page,
  }) => {
    const doc = animation(320, 240, 10, true);
    await openApp(page, doc);
    const full = await canvasPixels(page);
    const slider = page.getByRole('slider', { name: 'Animation time' });
    // A drag fires `input` events; `change` comes when the pointer lets go.
    await scrubTo(page, 0.5);
    await expect(label(page)).toHaveText('0.5 s / 1.0 s · frame 6/11');
    await waitRendered(page);
    const shown = await canvasPixels(page);
    const expected = await sampledPixels(page, doc, 0.5);
    expect([shown.width, shown.height]).toEqual([160, 120]);
    expect(distinctColors(shown)).toBeGreaterThan(50);
    expect(differingFraction(shown, expected)).toBeLessThan(0.02);
    // Not either keyframe: the frame between them.
    expect(differingFraction(shown, await sampledPixels(page, doc, 0))).toBeGreaterThan(0.2);

    await slider.evaluate((input: HTMLInputElement) =>
      input.dispatchEvent(new Event('change', { bubbles: true })),
    );
    await expect.poll(async () => (await canvasPixels(page)).width).toBe(full.width);
    await waitRendered(page);
  });

  test("a scrubbed frame of a fitted palette has the video frame's colors, not those of its still", async ({
    page,
  }) => {
    // in and out again: the levels peak at the middle keyframe, and the frames around it lie below them
    const there = animation(320, 240, 10);
    const doc = { ...there, keyframes: [...there.keyframes, there.keyframes[0]!] };
    await openApp(page, doc);
    await scrubTo(page, 1);
    await expect(label(page)).toHaveText('1.0 s / 2.0 s · frame 11/21');
    await waitRendered(page);
    const shown = Buffer.from((await canvasPixels(page)).data);
    // the video of the animation at the preview's size: its frame 11 is colored with the levels averaged
    // over the frames around it (`scene/frameLevels.ts`), which the same document, frame and size give
    const size = previewSize(doc);
    const render = await page.context().newPage();
    await openRenderPage(render);
    const result = await exportVideo(
      render,
      { ...doc, settings: { ...doc.settings, ...size, bitrate: 8_000_000 } },
      { encoder: 'webcodecs' },
    );
    const [frame] = (await decodeFrames(render, await demux(videoBytes(result)), [10])).map((b64) =>
      Buffer.from(b64, 'base64'),
    );
    await render.close();
    // the still of the same keyframe fits the palette to its own levels
    const still = Buffer.from((await sampledPixels(page, doc, 1)).data);
    const toVideo = meanDifference(shown, frame!);
    const toStill = meanDifference(shown, still);
    console.log(
      `scrubbed frame against the video's: ${toVideo.toFixed(2)}, against its still: ${toStill.toFixed(2)}`,
    );
    expect(toVideo).toBeLessThan(5);
    expect(toStill).toBeGreaterThan(3 * toVideo);
  });
});

test.describe('export video in the app', () => {
  test('downloads the clip; progress shows frames and time left; cancel stops it', async ({ page }) => {
    await openApp(page, animation(64, 48, 3));
    const exportRoot = page.locator('.chaos-video-export');
    await expect(exportRoot).toHaveAttribute('data-video-export', 'idle');
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.getByRole('button', { name: 'Export video', exact: true }).click(),
    ]);
    expect(download.suggestedFilename()).toBe('chaos.mp4');
    const clip = await demux(new Uint8Array(await readFile((await download.path())!)));
    expect(clip.packets.length).toBe(4);
    expect([clip.width, clip.height]).toEqual([64, 48]);
    await expect(exportRoot).toHaveAttribute('data-video-export', 'done');

    // A longer clip: watch the progress, then cancel part way (long enough that the cancel always lands
    // before the end, however fast the machine draws).
    await page.evaluate((d) => window.chaos!.setDocument(d), animation(320, 240, 600) as unknown);
    await waitRendered(page);
    let downloads = 0;
    page.on('download', () => downloads++);
    await page.getByRole('button', { name: 'Export video', exact: true }).click();
    await expect(exportRoot).toHaveAttribute('data-video-export', 'running');
    const progress = exportRoot.locator('progress');
    await expect(page.getByRole('progressbar', { name: 'Video export progress' })).toBeVisible();
    await expect(progress).toHaveAttribute('max', '601');
    await expect(page.locator('[data-role="video-progress"]')).toHaveText(
      /^frame ([2-9]|\d\d+) \/ 601 · (\d+ min )?\d+ s left$/,
    );
    await page.locator('[data-action="cancel-video"]').click();
    await expect(exportRoot).toHaveAttribute('data-video-export', 'cancelled');
    const stoppedAt = Number(await progress.evaluate((p: HTMLProgressElement) => p.value));
    expect(stoppedAt).toBeLessThan(601);
    await expect(page.getByRole('button', { name: 'Export video', exact: true })).toBeVisible();
    // The app still renders afterwards, and nothing was downloaded.
    await waitRendered(page);
    expect(downloads).toBe(0);
  });
});
