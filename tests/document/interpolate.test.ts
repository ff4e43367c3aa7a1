import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../src/document/document.ts';
import {
  blendAt,
  decimalLog10,
  formatDecimal,
  interpolateKeyframes,
  oklabToSrgb,
  parseDecimal,
  srgbToOklab,
  unwrapAngles,
} from '../../src/document/interpolate.ts';
import { keyframeSchema, type Keyframe } from '../../src/document/schema.ts';

const kf = (value: unknown): Keyframe => keyframeSchema.parse(value);
const render = (k: Keyframe) =>
  k.render as unknown as { center: [string, string]; scale: string; rotation: number };

/** exact difference a − b of decimal strings, as a double (enough for error ratios) */
function diff(a: string, b: string): number {
  const x = parseDecimal(a);
  const y = parseDecimal(b);
  const e = Math.min(x.e, y.e);
  const m = x.m * 10n ** BigInt(x.e - e) - y.m * 10n ** BigInt(y.e - e);
  return Number(formatDecimal({ m, e }));
}

describe('interpolation kinds', () => {
  it('linear: plain numbers blend by weight (coloring offset, julia c)', () => {
    const a = kf({ fractal: { type: 'julia', c: [-0.8, 0.2] }, shader: { type: 'smooth', offset: 0 } });
    const b = kf({ fractal: { type: 'julia', c: [0.2, -0.6] }, shader: { type: 'smooth', offset: 1 } });
    const mid = interpolateKeyframes([a, b], 0.25);
    expect(mid.shader.offset).toBeCloseTo(0.25, 14);
    expect(mid.fractal.c).toEqual([expect.closeTo(-0.55, 14), expect.closeTo(0, 14)]);
  });

  it('log: a bailout or density moves at constant ratio', () => {
    const a = kf({ fractal: { type: 'mandelbrot', bailout: 2 } });
    const b = kf({ fractal: { type: 'mandelbrot', bailout: 200 } });
    expect(interpolateKeyframes([a, b], 0.5).fractal.bailout).toBeCloseTo(20, 10);
  });

  it('angle: rotation takes the shortest arc, across ±π', () => {
    const a = kf({ render: { method: 'complexPlot', rotation: 3 } });
    const b = kf({ render: { method: 'complexPlot', rotation: -3 } });
    // 3 → −3 the short way is +0.283 through π, not −6 through 0.
    expect(render(interpolateKeyframes([a, b], 0.5)).rotation).toBeCloseTo(Math.PI, 12);
    expect(unwrapAngles([0.1, 2 * Math.PI + 0.2, -0.1], 0)).toEqual([
      0.1,
      expect.closeTo(0.2, 12),
      expect.closeTo(-0.1, 12),
    ]);
  });

  it('color: blends in OKLab (black → white passes perceptual mid-gray, not #808080)', () => {
    const a = kf({ shader: { type: 'smooth', interior: '#000000' } });
    const b = kf({ shader: { type: 'smooth', interior: '#ffffff' } });
    const mid = interpolateKeyframes([a, b], 0.5).shader.interior as string;
    // OKLab L = 0.5 is linear luminance 0.125, sRGB 0.389 → 99 = 0x63.
    expect(mid).toBe('#636363');
    for (const rgb of [
      [1, 0, 0],
      [0.2, 0.7, 0.1],
      [0, 0, 1],
    ] as [number, number, number][]) {
      oklabToSrgb(srgbToOklab(rgb)).forEach((c, i) => expect(c).toBeCloseTo(rgb[i]!, 6));
    }
  });

  it('step: integers and enums hold until the next keyframe', () => {
    const a = kf({
      fractal: { type: 'mandelbrot', iterations: 100, power: 2 },
      shader: { type: 'smooth', palette: 'fire' },
    });
    const b = kf({
      fractal: { type: 'mandelbrot', iterations: 5000, power: 3 },
      shader: { type: 'smooth', palette: 'ocean' },
    });
    const late = interpolateKeyframes([a, b], 0.99);
    expect(late.fractal).toMatchObject({ iterations: 100, power: 2 });
    expect(late.shader.palette).toBe('fire');
    expect(interpolateKeyframes([a, b], 1).fractal).toMatchObject({ iterations: 5000, power: 3 });
  });

  it('another fractal or coloring on the next keyframe is a cut, not a blend', () => {
    const a = kf({ fractal: { type: 'mandelbrot' } });
    const b = kf({ fractal: { type: 'julia' } });
    expect(interpolateKeyframes([a, b], 0.7).fractal.type).toBe('mandelbrot');
    expect(interpolateKeyframes([a, b], 1).fractal.type).toBe('julia');
  });

  it('decimal: a pan at constant scale is exact in decimal', () => {
    const a = kf({ render: { method: 'complexPlot', center: ['0.1', '-2'], scale: '0.001' } });
    const b = kf({
      render: { method: 'complexPlot', center: ['0.3000000000000000000000000001', '2'], scale: '0.001' },
    });
    const mid = render(interpolateKeyframes([a, b], 0.5));
    expect(mid.center).toEqual(['0.20000000000000000000000000005', '0']);
    expect(mid.scale).toBe('0.001');
  });

  it('logDecimal: scale moves geometrically, beyond the double range', () => {
    const a = kf({ render: { method: 'complexPlot', scale: '1' } });
    const b = kf({ render: { method: 'complexPlot', scale: '1e-30' } });
    expect(decimalLog10(render(interpolateKeyframes([a, b], 0.5)).scale)).toBeCloseTo(-15, 12);
    expect(decimalLog10(render(interpolateKeyframes([a, b], 0.1)).scale)).toBeCloseTo(-3, 12);
    const deep = [
      kf({ render: { method: 'complexPlot', scale: '1e-300' } }),
      kf({ render: { method: 'complexPlot', scale: '1e-500' } }),
    ];
    expect(decimalLog10(render(interpolateKeyframes(deep, 0.5)).scale)).toBeCloseTo(-400, 9);
  });
});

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
