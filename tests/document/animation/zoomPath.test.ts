import { describe, expect, it } from 'vitest';
import { decimalLog10, decToNumber, parseDec, subDec } from '../../../src/core/decimal.ts';
import { interpolateKeyframes } from '../../../src/document/animation/keyframes.ts';
import { keyframeSchema, type Keyframe } from '../../../src/document/schema.ts';

const kf = (value: unknown): Keyframe => keyframeSchema.parse(value);
const render = (k: Keyframe) =>
  k.render as unknown as { center: [string, string]; scale: string; rotation: number };

/** exact difference a − b of decimal strings, as a double (enough for error ratios) */
function diff(a: string, b: string): number {
  return decToNumber(subDec(parseDec(a), parseDec(b)));
}

describe('zoom 1 → 1e-30 follows the target', () => {
  const target: [string, string] = [
    '-0.743643887037158704752191506114774',
    '0.131825904205311970493132056385139',
  ];
  const a = kf({ render: { method: 'complexPlot', center: ['-0.5', '0'], scale: '1' } });
  const b = kf({ render: { method: 'complexPlot', center: target, scale: '1e-30' } });
  const start = [diff(target[0], '-0.5'), diff(target[1], '0')];

  it('keeps the target where it was on screen, in view units, to 1e-12 at every depth', () => {
    for (let k = 1; k < 200; k++) {
      const u = k / 200;
      const r = render(interpolateKeyframes([a, b], u));
      const s = 10 ** decimalLog10(r.scale);
      // Exact: target − center = (target − c0)·(s − s1)/(s0 − s1); in view units that tends to 0 only near the end.
      const expected = (s - 1e-30) / (1 - 1e-30) / s;
      for (const axis of [0, 1]) {
        const onScreen = diff(target[axis]!, r.center[axis]!) / s;
        expect(Math.abs(onScreen - start[axis]! * expected)).toBeLessThan(1e-12 * Math.abs(start[axis]!));
      }
    }
  });

  it('lands on the target exactly and drifts less than a thousandth of a pixel on the way in', () => {
    expect(render(interpolateKeyframes([a, b], 1)).center).toEqual(target);
    const r = render(interpolateKeyframes([a, b], 0.9999));
    const s = 10 ** decimalLog10(r.scale);
    const pixel = s / 720;
    const want = (start[0]! * (s - 1e-30)) / (1 - 1e-30);
    expect(Math.abs(diff(target[0], r.center[0]) - want)).toBeLessThan(pixel * 1e-3);
  });

  it('a straight (naive) center blend would have lost the target: ours keeps it within the first view', () => {
    const r = render(interpolateKeyframes([a, b], 0.5));
    const s = 10 ** decimalLog10(r.scale);
    const onScreen = Math.hypot(diff(target[0], r.center[0]), diff(target[1], r.center[1])) / s;
    expect(onScreen).toBeLessThan(0.3);
    const naive = Math.hypot(start[0]! / 2, start[1]! / 2) / s;
    expect(naive).toBeGreaterThan(1e13);
  });
});
