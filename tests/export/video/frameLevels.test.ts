import { describe, expect, it, vi } from 'vitest';
import { sampleFrame } from '../../../src/document/animation/timeline.ts';
import { parseDocument } from '../../../src/document/document.ts';
import { createFrameRenderer } from '../../../src/export/video/frames.ts';
import { videoConfig } from '../../../src/export/video/videoConfig.ts';
import type { SceneSpec } from '../../../src/scene/sceneSpec.ts';
import { frameLevels } from '../../../src/scene/frameLevels.ts';
import { SEAHORSE } from '../../support/referenceCases.ts';
import { resolvedScene } from '../../support/resolvedScene.ts';

// the scenes the export hands its renderer, which draws nothing
const drawn = vi.hoisted((): SceneSpec[] => []);
vi.mock('../../../src/renderers/dispatch.ts', async (importOriginal) => ({
  ...(await importOriginal<typeof import('../../../src/renderers/dispatch.ts')>()),
  offscreenDispatcher: () => ({
    device: undefined,
    renderer: () =>
      Promise.resolve({
        device: undefined,
        renderPixels: (spec: SceneSpec) => {
          drawn.push(spec);
          return Promise.resolve({ pixels: new Uint8Array(4 * spec.width * spec.height) });
        },
      }),
    dispose: () => undefined,
  }),
}));

describe('video frames', () => {
  it('are colored with the levels of their neighbourhood, the ends and a one-frame video with their stills’', async () => {
    const parsed = parseDocument({
      settings: { framesPerKeyframe: 8, width: 48, height: 28, backend: 'webgl2' },
      keyframes: ['1e-3', '1e-4'].map((scale) => ({
        fractal: { type: 'mandelbrot', iterations: 'auto' },
        render: { method: 'complexPlot', center: SEAHORSE, scale },
      })),
    });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    const doc = parsed.doc;
    const config = videoConfig(doc);
    const size = { width: config.width, height: config.height };
    const frames = createFrameRenderer(doc, config);
    const last = config.frames - 1;
    for (let n = 0; n <= last; n++) {
      await frames.render(n);
      const levels = drawn.at(-1)!.viewLevels;
      expect(levels!.length).toBeGreaterThan(1);
      const still = await resolvedScene(sampleFrame(doc, n), size);
      expect(levels).toEqual(await frameLevels(doc, n, still));
      // between its ends, a frame's levels are not those of its still
      const own = still.viewLevels;
      if (n === 0 || n === last) expect(levels).toEqual(own);
      else expect(levels).not.toEqual(own);
    }
    frames.dispose();

    const still = { ...doc, keyframes: doc.keyframes.slice(0, 1) };
    const one = createFrameRenderer(still, videoConfig(still));
    await one.render(0);
    one.dispose();
    expect(drawn.at(-1)!.viewLevels).toEqual((await resolvedScene(still.keyframes[0]!, size)).viewLevels);
  });
});
