import { describe, expect, it } from 'vitest';
import { decimalLog10 } from '../../../src/core/decimal.ts';
import { parseDocument } from '../../../src/document/document.ts';
import { blendAt } from '../../../src/document/animation/easing.ts';
import { interpolateKeyframes } from '../../../src/document/animation/keyframes.ts';
import { keyframeSchema, type Keyframe } from '../../../src/document/schema.ts';

const kf = (value: unknown): Keyframe => keyframeSchema.parse(value);
const render = (k: Keyframe) =>
  k.render as unknown as { center: [string, string]; scale: string; rotation: number };

describe('easing', () => {
  const xs = (values: number[], easing?: string) =>
    values.map((offset) => kf({ shader: { type: 'smooth', offset }, ...(easing ? { easing } : {}) }));

  it('linear, smooth and Catmull–Rom weights sum to 1', () => {
    for (const easing of ['linear', 'smooth', 'catmullRom'] as const) {
      for (const p of [0, 0.3, 1.5, 2.99]) {
        expect(blendAt(4, p, easing).points.reduce((s, q) => s + q.weight, 0)).toBeCloseTo(1, 14);
      }
    }
  });

  it('smooth starts and ends slowly', () => {
    const frames = xs([0, 1], 'smooth');
    expect(interpolateKeyframes(frames, 0.25).shader.offset).toBeCloseTo(0.15625, 14);
    expect(interpolateKeyframes(frames, 0.5).shader.offset).toBeCloseTo(0.5, 14);
  });

  it('Catmull–Rom passes through the keyframes and bends with its neighbours', () => {
    const frames = xs([0, 0.2, 0.6, 0.8], 'catmullRom');
    expect(interpolateKeyframes(frames, 2).shader.offset).toBe(0.6);
    // Middle segment at u = ½: (−p0 + 9p1 + 9p2 − p3)/16.
    expect(interpolateKeyframes(frames, 1.5).shader.offset).toBeCloseTo(
      (-0 + 9 * 0.2 + 9 * 0.6 - 0.8) / 16,
      14,
    );
    expect(interpolateKeyframes(xs([0, 0.2, 0.6, 0.8]), 1.5).shader.offset).toBeCloseTo(0.4, 14);
  });

  it('Catmull–Rom on a zoom keeps the center in the zoom frame', () => {
    const view = (center: [string, string], scale: string) =>
      kf({ render: { method: 'complexPlot', center, scale }, easing: 'catmullRom' });
    const frames = [view(['0', '0'], '1'), view(['0.25', '0'], '1e-10'), view(['0.25', '1e-12'], '1e-20')];
    for (const p of [0.2, 0.8, 1.3, 1.9]) {
      const r = render(interpolateKeyframes(frames, p));
      expect(Number.isFinite(decimalLog10(r.scale))).toBe(true);
      expect(r.center.every((c) => /^-?\d+(\.\d+)?$/.test(c))).toBe(true);
    }
  });

  it('the document keeps easing optional and names a bad one', () => {
    expect('easing' in kf({})).toBe(false);
    expect(kf({ easing: 'smooth' }).easing).toBe('smooth');
    const bad = parseDocument({ keyframes: [{ easing: 'bouncy' }] });
    expect(bad.ok).toBe(false);
    if (!bad.ok)
      expect(bad.errors[0]).toMatch(
        /^keyframes\[0\]\.easing: expected one of "linear", "smooth", "catmullRom"/,
      );
  });
});
