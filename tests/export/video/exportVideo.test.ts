import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../../src/document/document.ts';
import type { FrameEncoder } from '../../../src/export/video/encoders/encoder.ts';
import { exportVideoWithStats, type VideoProgress } from '../../../src/export/video/exportVideo.ts';
import type { FrameRenderer } from '../../../src/export/video/frames.ts';

const parsed = parseDocument({
  settings: { width: 8, height: 6, fps: 10, framesPerKeyframe: 4 },
  keyframes: [{ shader: { type: 'smooth', offset: 0 } }, { shader: { type: 'smooth', offset: 1 } }],
});
if (!parsed.ok) throw new Error(parsed.errors.join('; '));
const doc = parsed.doc;

/** Frames whose first pixel is the frame's coloring offset × 255, each taking `ms`. */
function fakeFrames(
  ms: number,
  log: string[],
): (d: typeof doc, c: { width: number; height: number }) => FrameRenderer {
  return (_d, config) => ({
    async render(frame, signal) {
      log.push(`render ${frame}`);
      await new Promise((resolve) => setTimeout(resolve, ms));
      if (signal?.aborted) throw new DOMException('render cancelled', 'AbortError');
      const rgba = new Uint8Array(config.width * config.height * 4);
      rgba[0] = frame;
      return rgba;
    },
    dispose() {
      log.push('dispose');
    },
  });
}

function fakeEncoder(log: string[]): () => Promise<FrameEncoder> {
  return async () => ({
    name: 'webcodecs',
    async add(rgba, frame) {
      log.push(`add ${frame}:${rgba[0]}`);
    },
    async finish() {
      log.push('finish');
      return new Blob(['clip'], { type: 'video/mp4' });
    },
    async cancel() {
      log.push('cancel');
    },
  });
}

describe('exportVideo orchestration', () => {
  it('renders every frame in order, encodes it, reports progress with frame count and ETA, then frees all', async () => {
    const log: string[] = [];
    const progress: VideoProgress[] = [];
    const { blob, stats } = await exportVideoWithStats(doc, {
      frameRenderer: fakeFrames(1, log),
      encoderFactory: fakeEncoder(log),
      onProgress: (p) => progress.push(p),
    });
    expect(await blob.text()).toBe('clip');
    expect(stats).toMatchObject({
      encoder: 'webcodecs',
      config: { frames: 5, width: 8, height: 6, format: 'mp4' },
    });
    expect(log).toEqual([
      'render 0',
      'add 0:0',
      'render 1',
      'add 1:1',
      'render 2',
      'add 2:2',
      'render 3',
      'add 3:3',
      'render 4',
      'add 4:4',
      'finish',
      'dispose',
    ]);
    expect(progress.filter((p) => p.stage === 'rendering').map((p) => p.frame)).toEqual([1, 2, 3, 4, 5]);
    expect(progress.every((p) => p.frames === 5)).toBe(true);
    expect(progress[0]!.etaMs).toBeGreaterThan(0);
    expect(progress[4]!.etaMs).toBe(0);
  });

  it('separate stages render all frames before the encoder sees one', async () => {
    const log: string[] = [];
    await exportVideoWithStats(doc, {
      frameRenderer: fakeFrames(0, log),
      encoderFactory: fakeEncoder(log),
      separateStages: true,
    });
    expect(log.slice(0, 6)).toEqual(['render 0', 'render 1', 'render 2', 'render 3', 'render 4', 'add 0:0']);
  });

  it('cancel stops at once: no further frames, the encoder is cancelled and everything freed', async () => {
    const log: string[] = [];
    const controller = new AbortController();
    const run = exportVideoWithStats(doc, {
      frameRenderer: fakeFrames(20, log),
      encoderFactory: fakeEncoder(log),
      signal: controller.signal,
      onProgress: (p) => {
        if (p.frame === 2) controller.abort();
      },
    });
    await expect(run).rejects.toMatchObject({ name: 'AbortError' });
    expect(log).toContain('cancel');
    expect(log).toContain('dispose');
    expect(log).not.toContain('finish');
    expect(log.filter((l) => l.startsWith('render')).length).toBeLessThanOrEqual(3);
  });

  it('an already aborted signal renders nothing', async () => {
    const log: string[] = [];
    const controller = new AbortController();
    controller.abort();
    await expect(
      exportVideoWithStats(doc, {
        frameRenderer: fakeFrames(0, log),
        encoderFactory: fakeEncoder(log),
        signal: controller.signal,
      }),
    ).rejects.toMatchObject({ name: 'AbortError' });
    expect(log).toEqual([]);
  });
});
