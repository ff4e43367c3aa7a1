import { expect, test, type Page } from '@playwright/test';
import type { VideoRequestOptions, VideoResult } from '../src/export/renderApi.ts';
import { callRender, openRenderPage } from './renderPageClient.ts';
import { decodeEnds, demux, meanDifference, spread, exportVideo as requestVideo } from './videoClient.ts';

/**
 * Video export end to end: a two-keyframe 320×240, 10 fps animation through each encoder, read back with
 * mediabunny's demuxer, its first and last frames decoded by the browser and compared with renders of the
 * two keyframes.
 */
const WIDTH = 320;
const HEIGHT = 240;
const DOC = {
  settings: { width: WIDTH, height: HEIGHT, fps: 10, framesPerKeyframe: 10, bitrate: 4_000_000 },
  keyframes: [
    {
      fractal: { type: 'mandelbrot', iterations: 200 },
      render: { method: 'complexPlot', center: ['-0.5', '0'], scale: '2.5' },
    },
    {
      fractal: { type: 'mandelbrot', iterations: 200 },
      render: { method: 'complexPlot', center: ['-0.7453', '0.1127'], scale: '0.02', rotation: 0.5 },
    },
  ],
};
const FRAMES = 11;

function exportVideo(page: Page, opts: VideoRequestOptions): Promise<VideoResult> {
  return requestVideo(page, DOC, opts);
}

async function keyframePixels(page: Page, keyframe: number): Promise<Buffer> {
  const result = await callRender(page, 'rgba', DOC, { keyframe });
  if (!result.ok) throw new Error(result.error);
  return Buffer.from(result.base64, 'base64');
}

async function checkClip(page: Page, result: VideoResult, encoder: 'webcodecs' | 'ffmpeg'): Promise<void> {
  if (!result.ok) throw new Error(result.error);
  expect(result).toMatchObject({
    encoder,
    format: 'mp4',
    frames: FRAMES,
    width: WIDTH,
    height: HEIGHT,
    fps: 10,
  });
  const bytes = new Uint8Array(Buffer.from(result.base64, 'base64'));
  const clip = await demux(bytes);
  expect(clip.packets.length).toBe(FRAMES);
  expect(clip.duration).toBeCloseTo(FRAMES / 10, 3);
  expect([clip.width, clip.height]).toEqual([WIDTH, HEIGHT]);
  expect(clip.config.codec).toMatch(/^avc1\./);

  const [first, last] = (await decodeEnds(page, clip)).map((b64) => Buffer.from(b64, 'base64'));
  const a = await keyframePixels(page, 0);
  const b = await keyframePixels(page, 1);
  for (const image of [first!, last!, a, b]) expect(spread(image)).toBeGreaterThan(100);
  const firstToA = meanDifference(first!, a);
  const lastToB = meanDifference(last!, b);
  // H.264 at 4 Mbit/s on 320×240 (4:2:0 chroma) stays within a few levels; the other keyframe is far off.
  expect(firstToA).toBeLessThan(8);
  expect(lastToB).toBeLessThan(8);
  expect(meanDifference(first!, b)).toBeGreaterThan(3 * firstToA);
  console.log(
    `${encoder}: ${result.frames} frames, render ${result.renderMs.toFixed(0)} ms, encode ${result.encodeMs.toFixed(0)} ms, first Δ ${firstToA.toFixed(2)}, last Δ ${lastToB.toFixed(2)}`,
  );
}

test.describe('video export', () => {
  test.beforeEach(async ({ page }) => {
    await openRenderPage(page);
  });

  test('WebCodecs + mediabunny MP4: frames, duration, size and end frames match the keyframes', async ({
    page,
  }) => {
    await checkClip(page, await exportVideo(page, { encoder: 'webcodecs' }), 'webcodecs');
  });

  test('ffmpeg.wasm MP4 (served by the app): the same checks', async ({ page }) => {
    const coreRequests: string[] = [];
    page.on('request', (r) => {
      if (r.url().includes('ffmpeg-core')) coreRequests.push(new URL(r.url()).pathname);
    });
    await checkClip(page, await exportVideo(page, { encoder: 'ffmpeg' }), 'ffmpeg');
    expect(coreRequests).toEqual(
      expect.arrayContaining(['/ffmpeg/ffmpeg-core.js', '/ffmpeg/ffmpeg-core.wasm']),
    );
  });

  test('WebM (VP9 through WebCodecs) and GIF (ffmpeg.wasm) exports', async ({ page }) => {
    const webm = await exportVideo(page, { format: 'webm' });
    if (!webm.ok) throw new Error(webm.error);
    expect(webm).toMatchObject({
      encoder: 'webcodecs',
      format: 'webm',
      mimeType: expect.stringMatching(/^video\/webm/),
    });
    const clip = await demux(new Uint8Array(Buffer.from(webm.base64, 'base64')));
    expect(clip.config.codec).toMatch(/^vp09\./);
    expect(clip.packets.length).toBe(FRAMES);
    expect([clip.width, clip.height]).toEqual([WIDTH, HEIGHT]);

    const gif = await exportVideo(page, { format: 'gif' });
    if (!gif.ok) throw new Error(gif.error);
    expect(gif).toMatchObject({ encoder: 'ffmpeg', format: 'gif', mimeType: 'image/gif' });
    const bytes = Buffer.from(gif.base64, 'base64');
    expect(bytes.subarray(0, 6).toString('latin1')).toBe('GIF89a');
    expect([bytes.readUInt16LE(6), bytes.readUInt16LE(8)]).toEqual([WIDTH, HEIGHT]);
    // One graphic control extension (21 F9) per frame.
    let controls = 0;
    for (let k = 0; k + 1 < bytes.length; k++) if (bytes[k] === 0x21 && bytes[k + 1] === 0xf9) controls++;
    expect(controls).toBeGreaterThanOrEqual(FRAMES);
  });

  test('bad options and documents come back as messages naming the field', async ({ page }) => {
    const bad = await page.evaluate(() => window.chaosRender!.video({ settings: { fps: 0 } }, {}));
    expect(bad).toEqual({ ok: false, error: 'settings.fps: expected an integer ≥ 1' });
    const format = await page.evaluate(() => window.chaosRender!.video({}, { format: 'avi' as never }));
    expect(format).toEqual({ ok: false, error: 'format: expected one of "mp4", "webm", "gif"' });
  });
});
