import { describe, expect, it } from 'vitest';
import { decimalLog10 } from '../../../src/core/decimal.ts';
import { interpolateKeyframes, unwrapAngles } from '../../../src/document/animation/keyframes.ts';
import { keyframeSchema, type Keyframe } from '../../../src/document/schema.ts';

const kf = (value: unknown): Keyframe => keyframeSchema.parse(value);
const render = (k: Keyframe) =>
  k.render as unknown as { center: [string, string]; scale: string; rotation: number };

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
