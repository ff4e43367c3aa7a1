import { describe, expect, it } from 'vitest';
import { FIT_BINS } from '../../src/colorings/fit.ts';
import { parseDocument } from '../../src/document/document.ts';
import { frameRaise } from '../../src/scene/limitRaise.ts';
import { keyframeScene } from '../../src/scene/sceneSpec.ts';

function scene(iterations: number | 'auto') {
  const parsed = parseDocument({
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations },
        render: { method: 'complexPlot', center: ['-0.7453', '0.1127'], scale: '0.01' },
        shader: { type: 'smooth', fit: 'view' },
      },
    ],
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return keyframeScene(parsed.doc.keyframes[0]!, { width: 64, height: 36 });
}

describe('the raise of a frame', () => {
  it('raises an auto frame to the same view and size at twice its limit, its colors held', () => {
    const spec = scene('auto');
    expect(spec.limit?.mode).toBe('auto');
    const raise = frameRaise(spec)!;
    const open = spec.width * spec.height;
    // a tenth of the pixels the frame did not prove bounded at the limit: far more than the probe saw
    const next = raise({ points: open, proven: open / 4, atLimit: open / 10 }, spec)!;
    expect(next.iterations).toBe(2 * spec.iterations);
    expect(next.limit).toMatchObject({ mode: 'auto', iterations: 2 * spec.iterations });
    expect([next.width, next.height]).toEqual([spec.width, spec.height]);
    expect(next.keyframe).toBe(spec.keyframe);
    // the count levels the palette is fitted to stay those of the frame it started as
    expect(spec.viewLevels).toHaveLength(FIT_BINS + 1);
    expect(next.viewLevels).toEqual(spec.viewLevels);
    // few pixels at the limit: done
    expect(raise({ points: open, proven: open / 4, atLimit: 0 }, next)).toBeUndefined();
  });

  it('never raises a fixed limit', () => {
    expect(frameRaise(scene(500))).toBeUndefined();
  });
});
