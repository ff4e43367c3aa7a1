import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../src/document/document.ts';
import { deepChannels, type DeltaPasses } from '../../src/precision/pipeline/deepFrame.ts';
import { deepLimitRaise } from '../../src/renderers/deepRaise.ts';
import { deepRenderStats } from '../../src/renderers/deepStats.ts';
import { atLimitShare, type IterationChoice } from '../../src/scene/iterationLimit.ts';
import { limitRaiser, RAISE_SHARE } from '../../src/scene/limitRaise.ts';
import { keyframeScene } from '../../src/scene/sceneSpec.ts';
import { SEAHORSE } from '../support/referenceCases.ts';

/** The CPU's double deltas serve this device's deep views: no GPU pass runs. */
const device = { softwareGl: true, renderer: 'SwiftShader' };
const noGpu: DeltaPasses = {
  backend: 'none',
  iterate: () => Promise.reject(new Error('a double-delta frame ran GPU passes')),
};

describe('a deep frame raised through the renderers’ seam', () => {
  it('ends at the limit the scene’s raise chose, with its census, equal to a frame at that limit', async () => {
    const parsed = parseDocument({
      keyframes: [{ render: { method: 'complexPlot', center: SEAHORSE, scale: '1e-14' } }],
    });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    const keyframe = parsed.doc.keyframes[0]!;
    const size = { width: 64, height: 36 };
    // a probe that under-chose: it saw none of its points at a limit most of the view's pixels pass
    const probe: IterationChoice = {
      mode: 'auto',
      iterations: 3000,
      census: { points: 100, proven: 0, atLimit: 0 },
      capped: false,
    };
    const spec = keyframeScene(keyframe, size, device, undefined, probe);
    expect(spec.deep?.deltas).toBe('double');
    expect(spec.deep?.maxiter).toBe(3000);
    const specs: number[] = [];
    const raise = limitRaiser((limit) => {
      specs.push(limit.iterations);
      return keyframeScene(keyframe, size, device, spec.viewLevels, limit);
    });
    const seam = deepLimitRaise(spec, raise, () => noGpu);
    const frame = { plan: spec.deep!, ...size, keepTrap: false };
    const channels = seam.limited(await deepChannels(frame, noGpu, seam.options));
    expect(specs).toEqual([6000, 12_000]);
    expect(seam.spec.limit?.iterations).toBe(12_000);
    expect(channels.plan).toEqual(seam.spec.deep);
    const stats = deepRenderStats(channels, 0, 0);
    expect(stats.raisedFrom).toBe(3000);
    expect(stats.limit?.iterations).toBe(12_000);
    expect(stats.limit?.census).toEqual(channels.census);
    // few enough are left at the final limit, and fewer than at the limit before
    expect(atLimitShare(channels.census)).toBeLessThanOrEqual(RAISE_SHARE);
    expect(atLimitShare(channels.census)).toBeGreaterThan(0);
    // a frame of the final spec, computed from the start after another view
    await deepChannels({ ...frame, plan: { ...frame.plan, center: ['0.3', '0.5'] } }, noGpu);
    const single = await deepChannels({ ...frame, plan: seam.spec.deep! }, noGpu);
    expect(Array.from(channels.pixels)).toEqual(Array.from(single.pixels));
  });

  it('asks nothing of a frame without a raise or without a limit', () => {
    const parsed = parseDocument({
      keyframes: [
        {
          fractal: { type: 'mandelbrot', iterations: 3000 },
          render: { method: 'complexPlot', center: SEAHORSE, scale: '1e-14' },
        },
      ],
    });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    const spec = keyframeScene(parsed.doc.keyframes[0]!, { width: 16, height: 9 }, device);
    const raise = limitRaiser(() => spec);
    expect(deepLimitRaise(spec, undefined, () => noGpu).options).toEqual({});
    const limited = {
      ...spec,
      limit: { mode: 'fixed', iterations: 3000, census: { points: 1, proven: 0, atLimit: 0 }, capped: false },
    } as const;
    expect(deepLimitRaise({ ...spec, limit: undefined }, raise, () => noGpu).options).toEqual({});
    const seam = deepLimitRaise(limited, raise, () => noGpu);
    // a fixed limit's raise is the scene's to refuse
    expect(
      seam.options.raiseLimit?.({ points: 100, proven: 0, atLimit: 100, provesNone: true }),
    ).toBeUndefined();
    expect(seam.spec).toBe(limited);
  });
});
