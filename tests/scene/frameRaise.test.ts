import { describe, expect, it } from 'vitest';
import { FIT_BINS } from '../../src/colorings/fit.ts';
import { parseDocument } from '../../src/document/document.ts';
import { describeLimit, type IterationChoice } from '../../src/scene/iterationLimit.ts';
import { frameRaise, provisionalRaise, settledLimit, type ProbeAnswer } from '../../src/scene/limitRaise.ts';
import { provisionalLimit, resolveLimit } from '../../src/scene/resolveLimit.ts';
import { keyframeScene } from '../../src/scene/sceneSpec.ts';
import { SEAHORSE } from '../support/referenceCases.ts';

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

describe('a deep frame started before its probe answered', () => {
  const size = { width: 64, height: 36 };
  function deep(iterations: number | 'auto') {
    const parsed = parseDocument({
      keyframes: [
        {
          fractal: { type: 'mandelbrot', iterations },
          render: { method: 'complexPlot', center: SEAHORSE, scale: '1e-12' },
          shader: { type: 'smooth' },
        },
      ],
    });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    const keyframe = parsed.doc.keyframes[0]!;
    const limit = provisionalLimit(keyframe, size);
    return { keyframe, limit, spec: keyframeScene(keyframe, size, undefined, undefined, limit) };
  }
  const auto = (iterations: number, atLimit = 0): IterationChoice => ({
    mode: 'auto',
    iterations,
    census: { points: 96, proven: 0, atLimit },
    capped: false,
  });
  const open = size.width * size.height;
  const many = { points: open, proven: 0, atLimit: open / 10 };
  const few = { points: open, proven: 0, atLimit: 0 };

  it('starts a fixed limit at once, with no census told until the frame’s pixels give one', () => {
    const { spec } = deep(5000);
    expect(spec.deep?.maxiter).toBe(5000);
    expect(spec.limit).toMatchObject({ mode: 'fixed', iterations: 5000, provisional: true });
    expect(describeLimit(spec.limit!)).toBe('iterations: 5000');
    expect(provisionalRaise(spec, () => undefined)).toBeUndefined();
    // most of the view at the limit: the notice a probed fixed limit tells, from the frame's census
    const drawn = { ...spec.limit!, census: { points: open, proven: 0, atLimit: open * 0.6 } };
    const settled = settledLimit(drawn, undefined);
    expect(settled.limit).toEqual({ mode: 'fixed', iterations: 5000, census: drawn.census, capped: false });
    expect(settled.notice).toBe('most pixels reached the iteration limit of 5000: try auto');
    expect(describeLimit(settled.limit!)).toBe('iterations: 5000, 60.0 % at the limit');
  });

  it('starts auto at the depth’s limit and continues it to the probe’s choice, then raises as that frame', () => {
    const { spec } = deep('auto');
    const start = spec.limit!.iterations;
    expect(spec.limit).toMatchObject({ mode: 'auto', provisional: true });
    expect(spec.iterations).toBe(start);
    const probe: { answer?: ProbeAnswer } = {};
    const raise = provisionalRaise(spec, () => probe.answer)!;
    // not answered yet: the frame ends, for the caller to draw again at the choice
    expect(raise(many, spec)).toBeUndefined();
    probe.answer = { choice: auto(2 * start + 500) };
    const chosen = raise(few, spec)!;
    expect(chosen.iterations).toBe(2 * start + 500);
    expect(chosen.limit).toEqual(probe.answer.choice);
    // from there the frame's own census raises it, as a frame started at the choice
    const raised = raise(many, chosen)!;
    expect(raised.limit).toMatchObject({ mode: 'auto', iterations: 2 * (2 * start + 500) });
    expect(raise(few, raised)).toBeUndefined();
  });

  it('raises a frame the probe chose the same limit for as that frame, and ends one it chose lower', () => {
    const { spec } = deep('auto');
    const start = spec.limit!.iterations;
    const same = provisionalRaise(spec, () => ({ choice: auto(start) }))!;
    expect(same(many, spec)?.limit).toMatchObject({ mode: 'auto', iterations: 2 * start });
    expect(provisionalRaise(spec, () => ({ choice: auto(start) }))!(few, spec)).toBeUndefined();
    const lower = provisionalRaise(spec, () => ({ choice: auto(start - 1) }))!;
    expect(lower(many, spec)).toBeUndefined();
    expect(lower(many, spec)).toBeUndefined();

    // shown: the probe's choice with the frame's census; none where the probe chose none
    const drawn = { ...spec.limit!, census: few };
    expect(settledLimit(drawn, { choice: auto(start, 3) }).limit).toEqual({ ...auto(start), census: few });
    expect(settledLimit(drawn, { choice: undefined }).limit).toBeUndefined();
    // a limit that was never provisional is shown as the frame reports it
    expect(settledLimit(auto(start), undefined)).toEqual({ limit: auto(start), notice: undefined });
  });

  it('waits for a limit the probe already chose', async () => {
    const { keyframe, limit } = deep(5000);
    expect(limit).toMatchObject({ mode: 'fixed', iterations: 5000, provisional: true });
    await resolveLimit(keyframe, size);
    expect(provisionalLimit(keyframe, size)).toBeUndefined();
    // a shallow view's limit is never provisional
    expect(provisionalLimit(scene('auto').keyframe, size)).toBeUndefined();
  });
});
