import { describe, expect, it } from 'vitest';
import { escapeColorings } from '../../src/colorings/index.ts';
import { hsvToRgb } from '../../src/colorings/color.ts';
import { iterationFraction } from '../../src/colorings/fraction.ts';
import { pcg, pixelHash } from '../../src/colorings/hash.ts';
import { hexToRgb } from '../../src/core/color.ts';
import { paletteStops } from '../../src/colorings/palettes.ts';
import type { ColoringPlugin, EscapeChannels } from '../../src/plugins/types.ts';

const ITER = 100;
const ch = (count: number, extra: Partial<EscapeChannels> = {}): EscapeChannels => ({
  count,
  cls: count >= 0 ? 0 : 1,
  nu: count >= 0 ? count : -1,
  trap: 0,
  ...extra,
});

function referenceOf(id: string, params: Record<string, unknown> = {}, iterations = ITER) {
  const plugin = escapeColorings.find((c) => c.id === id) as ColoringPlugin;
  return plugin.reference!(plugin.schema.parse({ type: id, ...params }), { iterations });
}

function expectRgb(actual: readonly number[], expected: readonly number[]): void {
  expect(actual).toHaveLength(3);
  for (let k = 0; k < 3; k++) expect(actual[k]).toBeCloseTo(expected[k]!, 12);
}

describe('iteration fraction', () => {
  it('is count / iterations, 1 for bounded points, clamped, NaN-safe', () => {
    expect(iterationFraction(ch(0), ITER, 'linear')).toBe(0);
    expect(iterationFraction(ch(25), ITER, 'linear')).toBe(0.25);
    expect(iterationFraction(ch(ITER), ITER, 'linear')).toBe(1);
    expect(iterationFraction(ch(-1), ITER, 'linear')).toBe(1);
    expect(iterationFraction(ch(5 * ITER), ITER, 'linear')).toBe(1);
    expect(iterationFraction(ch(NaN), ITER, 'linear')).toBe(1);
    expect(iterationFraction(ch(Infinity), ITER, 'log')).toBe(1);
  });

  it('spreads low counts with the sqrt and log curves, keeping 0 and 1 fixed', () => {
    expect(iterationFraction(ch(25), ITER, 'sqrt')).toBeCloseTo(0.5, 15);
    expect(iterationFraction(ch(9), 99, 'log')).toBeCloseTo(0.5, 15);
    for (const curve of ['linear', 'sqrt', 'log'] as const) {
      expect(iterationFraction(ch(0), ITER, curve)).toBe(0);
      expect(iterationFraction(ch(ITER), ITER, curve)).toBe(1);
    }
  });

  it('does not divide by zero for an iteration cap of 0', () => {
    expect(iterationFraction(ch(0), 0, 'log')).toBe(0);
  });
});

describe('iterative', () => {
  const orange = hexToRgb('#ffb347');
  it('is the color times the fraction (the seed: percent × color)', () => {
    const f = referenceOf('iterative');
    expectRgb(f(ch(0), 0, 0), [0, 0, 0]);
    expectRgb(
      f(ch(50), 0, 0),
      orange.map((v) => v / 2),
    );
    expectRgb(f(ch(ITER), 0, 0), orange);
    expectRgb(f(ch(-1), 0, 0), orange);
  });
  it('inkblot keeps only 0 and 1: escaped black, bounded the color', () => {
    const f = referenceOf('iterative', { inkblot: true, color: '#ffffff' });
    expectRgb(f(ch(0), 0, 0), [0, 0, 0]);
    expectRgb(f(ch(ITER), 0, 0), [0, 0, 0]);
    expectRgb(f(ch(-1), 0, 0), [1, 1, 1]);
  });
});

describe('monochromatic, dichromatic, trichromatic', () => {
  it('monochromatic goes black → color → white and paints the interior', () => {
    const f = referenceOf('monochromatic', { color: '#ff0000', interior: '#00ff00', curve: 'linear' });
    expectRgb(f(ch(0), 0, 0), [0, 0, 0]);
    expectRgb(f(ch(25), 0, 0), [0.5, 0, 0]);
    expectRgb(f(ch(50), 0, 0), [1, 0, 0]);
    expectRgb(f(ch(75), 0, 0), [1, 0.5, 0.5]);
    expectRgb(f(ch(ITER), 0, 0), [1, 1, 1]);
    expectRgb(f(ch(-1), 0, 0), [0, 1, 0]);
  });

  it('dichromatic blends from → to', () => {
    const f = referenceOf('dichromatic', {
      from: '#000000',
      to: '#ffffff',
      interior: '#ff0000',
      curve: 'linear',
    });
    expectRgb(f(ch(0), 0, 0), [0, 0, 0]);
    expectRgb(f(ch(30), 0, 0), [0.3, 0.3, 0.3]);
    expectRgb(f(ch(ITER), 0, 0), [1, 1, 1]);
    expectRgb(f(ch(-1), 0, 0), [1, 0, 0]);
  });

  it('trichromatic passes through the second color at half the budget', () => {
    const f = referenceOf('trichromatic', {
      first: '#ff0000',
      second: '#00ff00',
      third: '#0000ff',
      interior: '#ffffff',
      curve: 'linear',
    });
    expectRgb(f(ch(0), 0, 0), [1, 0, 0]);
    expectRgb(f(ch(25), 0, 0), [0.5, 0.5, 0]);
    expectRgb(f(ch(50), 0, 0), [0, 1, 0]);
    expectRgb(f(ch(75), 0, 0), [0, 0.5, 0.5]);
    expectRgb(f(ch(ITER), 0, 0), [0, 0, 1]);
    expectRgb(f(ch(-1), 0, 0), [1, 1, 1]);
  });
});

describe('smooth', () => {
  const stops = paletteStops('classic');
  it('maps nu through the palette, interior for bounded points, NaN-safe', () => {
    const f = referenceOf('smooth', { interior: '#102030' });
    expectRgb(f(ch(-1), 0, 0), hexToRgb('#102030'));
    expectRgb(f(ch(0, { nu: 0 }), 0, 0), stops[0]!);
    // nu with 0.25·log(nu + 1) = 1/5: exactly the second stop of five.
    expectRgb(f(ch(3, { nu: Math.exp(0.8) - 1 }), 0, 0), stops[1]!);
    expectRgb(f(ch(3, { nu: NaN }), 0, 0), stops[0]!);
    expectRgb(f(ch(3, { nu: -0.5 }), 0, 0), stops[0]!);
    expect(f(ch(3, { nu: Infinity }), 0, 0).every(Number.isFinite)).toBe(true);
  });
});

describe('orbit trap', () => {
  const stops = paletteStops('grayscale');
  it('reads the trap distance, wraps by density, and is NaN-safe', () => {
    const f = referenceOf('orbitTrap', { palette: 'grayscale', density: 2 });
    expectRgb(f(ch(5, { trap: 0 }), 0, 0), stops[0]!);
    expectRgb(f(ch(5, { trap: 0.125 }), 0, 0), [0.5, 0.5, 0.5]);
    expectRgb(f(ch(5, { trap: 0.5 }), 0, 0), stops[0]!);
    expectRgb(f(ch(-1, { trap: 0.125 }), 0, 0), [0.5, 0.5, 0.5]);
    expectRgb(f(ch(5, { trap: NaN }), 0, 0), stops[0]!);
    expect(f(ch(5, { trap: 1e30 }), 0, 0).every(Number.isFinite)).toBe(true);
  });
});

describe('random', () => {
  it('uses the PCG hash, matching a uint32 C implementation', () => {
    // Values from the reference C code (uint32_t arithmetic) of Jarzynski & Olano.
    expect([0, 1, 2, 12345, 4294967295].map(pcg)).toEqual([
      129708002, 2831084092, 2055130248, 4099845390, 3861530882,
    ]);
    expect(pixelHash(0, 0, 1)).toBe(594548367);
    expect(pixelHash(639, 359, 1)).toBe(1128567552);
    expect(pixelHash(3, 7, 2147483647)).toBe(1120354744);
  });

  it('takes the color bytes of the pixel hash, interior for bounded pixels', () => {
    const f = referenceOf('random', { interior: '#336699' });
    const h = pixelHash(639, 359, 1);
    expectRgb(f(ch(7), 639, 359), [((h >>> 16) & 255) / 255, ((h >>> 8) & 255) / 255, (h & 255) / 255]);
    expectRgb(f(ch(-1), 639, 359), hexToRgb('#336699'));
    const gray = referenceOf('random', { grayscale: true })(ch(7), 639, 359);
    expectRgb(gray, [(h & 255) / 255, (h & 255) / 255, (h & 255) / 255]);
  });

  it('looks like static: uniform bytes, no repeats between neighbours, new pattern per seed', () => {
    const f = referenceOf('random');
    const g = referenceOf('random', { seed: 2 });
    let sum = 0;
    let same = 0;
    let sameSeed = 0;
    const N = 128;
    for (let j = 0; j < N; j++) {
      for (let i = 0; i < N; i++) {
        const c = f(ch(3), i, j);
        sum += c[0] + c[1] + c[2];
        if (c.join() === f(ch(3), i + 1, j).join()) same++;
        if (c.join() === g(ch(3), i, j).join()) sameSeed++;
      }
    }
    expect(sum / (3 * N * N)).toBeGreaterThan(0.48);
    expect(sum / (3 * N * N)).toBeLessThan(0.52);
    expect(same).toBeLessThan(3);
    expect(sameSeed).toBeLessThan(3);
  });

  it('by count gives one color per iteration band, whatever the pixel', () => {
    const f = referenceOf('random', { by: 'count' });
    expect(f(ch(12), 0, 0)).toEqual(f(ch(12), 300, 200));
    expect(f(ch(12), 0, 0)).not.toEqual(f(ch(13), 0, 0));
  });
});

describe('root', () => {
  it('gives each root its own hue and the no-root class its own color', () => {
    const f = referenceOf('root', { shading: 0, saturation: 1, noRoot: '#808080' });
    const colors = [0, 1, 2, 3, 4].map((k) => f(ch(5, { cls: k }), 0, 0));
    expectRgb(colors[0]!, [1, 0, 0]);
    for (let a = 0; a < colors.length; a++) {
      for (let b = a + 1; b < colors.length; b++) {
        const distance = Math.hypot(...colors[a]!.map((v, k) => v - colors[b]![k]!));
        expect(distance).toBeGreaterThan(0.3);
      }
    }
    expectRgb(f(ch(-1, { cls: -1 }), 0, 0), hexToRgb('#808080'));
    expectRgb(f(ch(5, { cls: NaN }), 0, 0), hexToRgb('#808080'));
  });

  it('darkens with the convergence count, preferring the continuous count', () => {
    const f = referenceOf('root', { shading: 0.1, saturation: 0 });
    expectRgb(f(ch(0, { cls: 2, nu: 0 }), 0, 0), [1, 1, 1]);
    expectRgb(f(ch(10, { cls: 2, nu: 5 }), 0, 0), Array(3).fill(Math.exp(-0.5)));
    expectRgb(f(ch(10, { cls: 2, nu: NaN }), 0, 0), Array(3).fill(Math.exp(-1)));
    const counts = referenceOf('root', { shading: 0.1, saturation: 0, smooth: false });
    expectRgb(counts(ch(10, { cls: 2, nu: 5 }), 0, 0), Array(3).fill(Math.exp(-1)));
  });

  it('colors any escape fractal: escaped (class 0) and bounded (class 1) differ', () => {
    const f = referenceOf('root');
    expect(f(ch(3, { cls: 0 }), 0, 0)).not.toEqual(f(ch(-1, { cls: 1 }), 0, 0));
  });

  it('HSV conversion hits the primaries', () => {
    expectRgb(hsvToRgb(0, 1, 1), [1, 0, 0]);
    expectRgb(hsvToRgb(1 / 3, 1, 1), [0, 1, 0]);
    expectRgb(hsvToRgb(2 / 3, 1, 1), [0, 0, 1]);
    expectRgb(hsvToRgb(1, 1, 0.5), [0.5, 0, 0]);
    expectRgb(hsvToRgb(0.3, 0, 0.25), [0.25, 0.25, 0.25]);
  });
});

describe('every coloring on hostile channels', () => {
  const counts = [-1, 0, 1, ITER - 1, ITER, 10 * ITER, NaN, Infinity, -Infinity];
  const classes = [-1, 0, 1, 2, 7, NaN];
  const nus = [-1, 0, 0.5, 3.7, 1e30, NaN, Infinity, -Infinity];
  const traps = [0, 0.25, 2, 1e30, NaN, Infinity];
  it('always returns three finite components in [0, 1]', () => {
    for (const coloring of escapeColorings) {
      const f = coloring.reference!(coloring.schema.parse({ type: coloring.id }), { iterations: ITER });
      for (const count of counts)
        for (const cls of classes)
          for (const nu of nus)
            for (const trap of traps) {
              const rgb = f({ count, cls, nu, trap }, 5, 9);
              expect(rgb).toHaveLength(3);
              for (const v of rgb) {
                if (!(v >= 0 && v <= 1)) {
                  throw new Error(
                    `${coloring.id} gave ${rgb} for ${JSON.stringify({ count, cls, nu, trap })}`,
                  );
                }
              }
            }
    }
  });
});
