import { expect, test, type Page } from '@playwright/test';
import type { VideoResult } from '../src/export/renderApi.ts';
import { callRender, openRenderPage } from './renderPageClient.ts';
import { decodeEnds, demux, exportVideo, meanDifference, spread, videoBytes } from './videoClient.ts';

/**
 * Video export beyond the complex plot: a line drawing (`draw`) and a ray-march camera path export with the
 * right frame count and end frames equal to renders of their keyframes; cancel stops an export at once.
 */

async function keyframePixels(page: Page, doc: unknown, keyframe: number): Promise<Buffer> {
  const result = await callRender(page, 'rgba', doc, { keyframe });
  if (!result.ok) throw new Error(result.error);
  return Buffer.from(result.base64, 'base64');
}

/** Exports `doc` as MP4 and checks frames, duration, size and both end frames against keyframe renders. */
async function checkEnds(
  page: Page,
  doc: { settings: { width: number; height: number; fps: number } },
  frames: number,
  tolerance: number,
): Promise<{ first: number; last: number; backends: readonly string[] }> {
  const { width, height, fps } = doc.settings;
  const result = await exportVideo(page, doc, { encoder: 'webcodecs' });
  if (!result.ok) throw new Error(result.error);
  const clip = await demux(videoBytes(result));
  expect(result).toMatchObject({ frames, width, height, format: 'mp4' });
  expect(clip.packets.length).toBe(frames);
  expect(clip.duration).toBeCloseTo(frames / fps, 3);
  expect([clip.width, clip.height]).toEqual([width, height]);

  const [first, last] = (await decodeEnds(page, clip)).map((b64) => Buffer.from(b64, 'base64'));
  const a = await keyframePixels(page, doc, 0);
  const b = await keyframePixels(page, doc, 1);
  for (const image of [first!, last!, a, b]) expect(spread(image)).toBeGreaterThan(60);
  const firstToA = meanDifference(first!, a);
  const lastToB = meanDifference(last!, b);
  expect(firstToA).toBeLessThan(tolerance);
  expect(lastToB).toBeLessThan(tolerance);
  // The keyframes differ far more than the codec's error: each end frame is its own keyframe.
  expect(meanDifference(first!, b)).toBeGreaterThan(3 * firstToA);
  expect(meanDifference(last!, a)).toBeGreaterThan(3 * lastToB);
  return { first: firstToA, last: lastToB, backends: result.backends };
}

test.beforeEach(async ({ page }) => {
  await openRenderPage(page);
});

test('a line drawing (draw) exports; its end frames match PNG renders of the keyframes', async ({ page }) => {
  const solid = { type: 'solid', color: '#ffffff', background: '#000000' };
  const doc = {
    settings: { width: 320, height: 240, fps: 10, framesPerKeyframe: 8, bitrate: 4_000_000 },
    keyframes: [
      { fractal: { type: 'tree' }, render: { method: 'draw', rotation: 0 }, shader: solid },
      { fractal: { type: 'tree' }, render: { method: 'draw', rotation: 1.2 }, shader: solid },
    ],
  };
  // Thin white lines on black are the hardest case for 4:2:0 H.264; the mean stays within a few levels.
  const { first, last } = await checkEnds(page, doc, 9, 10);
  console.log(`draw video: first Δ ${first.toFixed(2)}, last Δ ${last.toFixed(2)}`);
});

test('a ray-march camera path exports with the right frame count and end frames', async ({ page }) => {
  const keyframe = (position: number[]) => ({
    fractal: { type: 'mengerSponge' },
    render: { method: 'rayMarch', samples: 1, camera: { position, target: [0, 0, 0], up: [0, 1, 0] } },
    shader: { type: 'surface', ambientOcclusion: 0, shadows: false },
  });
  const doc = {
    settings: { width: 160, height: 120, fps: 10, framesPerKeyframe: 6, bitrate: 4_000_000 },
    keyframes: [keyframe([2.4, 1.8, 3.2]), keyframe([3.4, -1.2, 1.6])],
  };
  const { first, last } = await checkEnds(page, doc, 7, 8);
  console.log(`ray-march video: first Δ ${first.toFixed(2)}, last Δ ${last.toFixed(2)}`);
});

test('a complex-plot zoom drawn by WebGPU: every frame on webgpu, its end frames WebGPU renders of the keyframes', async ({
  page,
}) => {
  const keyframe = (center: string[], scale: string) => ({
    fractal: { type: 'mandelbrot', iterations: 200 },
    render: { method: 'complexPlot', center, scale },
  });
  const doc = {
    settings: {
      width: 160,
      height: 96,
      fps: 10,
      framesPerKeyframe: 6,
      bitrate: 4_000_000,
      backend: 'webgpu',
    },
    keyframes: [keyframe(['-0.5', '0'], '2.5'), keyframe(['-0.7453', '0.1127'], '0.05')],
  };
  const { first, last, backends } = await checkEnds(page, doc, 7, 6);
  expect(backends).toEqual(['webgpu']);
  console.log(`WebGPU video: first Δ ${first.toFixed(2)}, last Δ ${last.toFixed(2)}`);
  // the option stands for the document's setting
  const gl = await exportVideo(page, doc, { encoder: 'webcodecs', backend: 'webgl2' });
  expect(gl.ok && gl.backends).toEqual(['webgl2']);
  const refused = await exportVideo(page, doc, { backend: 'metal' });
  expect(refused).toEqual({ ok: false, error: 'backend: expected one of "auto", "webgl2", "webgpu"' });
});

test('cancel stops an export at once, frees it, and the next export runs', async ({ page }) => {
  const doc = {
    settings: { width: 320, height: 240, fps: 10, framesPerKeyframe: 60 },
    keyframes: [
      { fractal: { type: 'mandelbrot', iterations: 400 } },
      { fractal: { type: 'mandelbrot', iterations: 400 }, render: { scale: '0.5' } },
    ],
  };
  type Held = Window & { cancelRun?: Promise<VideoResult> };
  await page.evaluate((d) => {
    (window as Held).cancelRun = window.chaosRender!.video(d, { id: 'clip', encoder: 'webcodecs' });
  }, JSON.stringify(doc));
  await page.waitForFunction(() => (window.chaosRender!.videoStatus('clip')?.frame ?? 0) >= 2);
  const outcome = await page.evaluate(async () => {
    const api = window.chaosRender!;
    const atCancel = api.videoStatus('clip')!.frame;
    const cancelled = api.cancelVideo('clip');
    const result = await (window as Held).cancelRun!;
    return { atCancel, cancelled, result, status: api.videoStatus('clip'), again: api.cancelVideo('clip') };
  });
  expect(outcome.cancelled).toBe(true);
  expect(outcome.result).toEqual({ ok: false, error: 'video export cancelled' });
  expect(outcome.status).toMatchObject({ state: 'cancelled', frames: 61 });
  // At most the frame in flight when cancel came finished; the other ~58 were never rendered.
  expect(outcome.status!.frame).toBeLessThanOrEqual(outcome.atCancel + 1);
  expect(outcome.again).toBe(false); // nothing of it is still running

  // The id, the GPU context and the encoder are free: a short export under the same id completes.
  const short = { ...doc, settings: { ...doc.settings, width: 64, height: 48, framesPerKeyframe: 2 } };
  const next = await exportVideo(page, short, { id: 'clip', encoder: 'webcodecs' });
  expect(next).toMatchObject({ ok: true, frames: 3, width: 64, height: 48 });
  expect(await page.evaluate(() => window.chaosRender!.videoStatus('clip'))).toMatchObject({
    state: 'done',
    frame: 3,
  });
});
