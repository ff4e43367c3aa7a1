import { describe, expect, it } from 'vitest';
import { julia, juliaSchema } from '../../src/fractals/escape/julia.ts';
import { inMainComponents, mandelbrot, mandelbrotSchema } from '../../src/fractals/escape/mandelbrot.ts';
import type { EscapeChannels } from '../../src/plugins/types.ts';
import { pixelToPoint } from '../../src/core/pixelContract.ts';

const noNeeds = { needs: [] } as const;

interface View {
  readonly name: string;
  readonly center: readonly [number, number];
  readonly scale: number;
  readonly width: number;
  readonly height: number;
  readonly iterations: number;
}

/** Counts of every pixel of a view, and how many pixels the fast path settled without the full cap. */
function counts(view: View, f: (x: number, y: number) => EscapeChannels): Int32Array {
  const out = new Int32Array(view.width * view.height);
  for (let j = 0; j < view.height; j++) {
    for (let i = 0; i < view.width; i++) {
      const [x, y] = pixelToPoint(i, j, view.width, view.height, view.center, view.scale);
      out[j * view.width + i] = f(x, y).count;
    }
  }
  return out;
}

function mismatches(a: Int32Array, b: Int32Array): number {
  let n = 0;
  for (let k = 0; k < a.length; k++) if (a[k] !== b[k]) n++;
  return n;
}

const mandelbrotViews: View[] = [
  { name: 'pub-full grid', center: [-0.5, 0], scale: 2.5, width: 640, height: 360, iterations: 500 },
  { name: 'cardioid cusp', center: [0.25, 0], scale: 0.02, width: 160, height: 90, iterations: 2000 },
  { name: 'period-2 bulb edge', center: [-0.75, 0.1], scale: 0.05, width: 160, height: 90, iterations: 2000 },
  {
    name: 'seahorse valley',
    center: [-0.7435, 0.1314],
    scale: 0.002,
    width: 160,
    height: 90,
    iterations: 3000,
  },
];

describe('Mandelbrot interior check and periodicity', () => {
  it.each(mandelbrotViews)('give the counts of plain iteration on $name', (view) => {
    const plain = mandelbrot.reference(
      mandelbrotSchema.parse({
        type: 'mandelbrot',
        iterations: view.iterations,
        interiorCheck: false,
        periodicity: false,
      }),
      noNeeds,
    );
    const fast = mandelbrot.reference(
      mandelbrotSchema.parse({ type: 'mandelbrot', iterations: view.iterations }),
      noNeeds,
    );
    const a = counts(view, plain);
    const b = counts(view, fast);
    expect(mismatches(a, b)).toBe(0);
    // The views must actually exercise the shortcut: some bounded pixels.
    expect(a.some((n) => n === -1)).toBe(true);
  });

  it('skips iteration for most interior pixels of the full view', () => {
    const view = mandelbrotViews[0]!;
    let inside = 0;
    let bounded = 0;
    const plain = mandelbrot.reference(
      mandelbrotSchema.parse({ type: 'mandelbrot', iterations: 500 }),
      noNeeds,
    );
    for (let j = 0; j < view.height; j++) {
      for (let i = 0; i < view.width; i++) {
        const [x, y] = pixelToPoint(i, j, view.width, view.height, view.center, view.scale);
        if (plain(x, y).count !== -1) continue;
        bounded++;
        if (inMainComponents(x, y)) inside++;
      }
    }
    expect(inside / bounded).toBeGreaterThan(0.85);
  });
});

describe('Julia periodicity', () => {
  it.each([
    {
      name: 'pub-julia grid',
      center: [0, 0] as const,
      scale: 2.4,
      width: 640,
      height: 360,
      iterations: 1000,
      c: [-0.8, 0.156],
    },
    {
      name: 'rabbit',
      center: [0, 0] as const,
      scale: 2.4,
      width: 160,
      height: 90,
      iterations: 2000,
      c: [-0.123, 0.745],
    },
    {
      name: 'basilica zoom',
      center: [0.2, 0.1] as const,
      scale: 0.3,
      width: 160,
      height: 90,
      iterations: 2000,
      c: [-1, 0],
    },
  ])('gives the counts of plain iteration on $name', (view) => {
    const plain = julia.reference(
      juliaSchema.parse({ type: 'julia', c: view.c, iterations: view.iterations, periodicity: false }),
      noNeeds,
    );
    const fast = julia.reference(
      juliaSchema.parse({ type: 'julia', c: view.c, iterations: view.iterations }),
      noNeeds,
    );
    expect(mismatches(counts(view, plain), counts(view, fast))).toBe(0);
  });
});

describe('other powers', () => {
  it.each([3, 4])(
    'multibrot power %i: the origin is bounded, far points escape at once, counts vary',
    (power) => {
      const f = mandelbrot.reference(
        mandelbrotSchema.parse({ type: 'mandelbrot', power, iterations: 200 }),
        noNeeds,
      );
      expect(f(0, 0)).toMatchObject({ count: -1, cls: 1 });
      expect(f(3, 0)).toMatchObject({ count: 1, cls: 0 });
      const view = { name: '', center: [0, 0] as const, scale: 3, width: 64, height: 36, iterations: 200 };
      const seen = new Set(counts(view, f));
      expect(seen.size).toBeGreaterThan(5);
      // Symmetry of z^p + c: conjugation, and rotation by 2π/(p − 1).
      const a = (2 * Math.PI) / (power - 1);
      for (const [x, y] of [
        [0.31, 0.42],
        [-0.6, 0.1],
        [0.05, -0.77],
      ] as const) {
        expect(f(x, -y).count).toBe(f(x, y).count);
        const rx = x * Math.cos(a) - y * Math.sin(a);
        const ry = x * Math.sin(a) + y * Math.cos(a);
        expect(Math.abs(f(rx, ry).count - f(x, y).count)).toBeLessThanOrEqual(1);
      }
    },
  );

  it('Julia with a non-integer power gives finite channels everywhere', () => {
    const f = julia.reference(
      juliaSchema.parse({ type: 'julia', power: 2.5, c: [-0.6, 0.3], iterations: 300 }),
      noNeeds,
    );
    let escaped = 0;
    for (let j = 0; j < 36; j++) {
      for (let i = 0; i < 64; i++) {
        const [x, y] = pixelToPoint(i, j, 64, 36, [0, 0], 3);
        const ch = f(x, y);
        for (const v of [ch.count, ch.cls, ch.nu, ch.trap]) expect(Number.isFinite(v)).toBe(true);
        if (ch.count >= 0) {
          escaped++;
          // In (n − 1, n] for a large bailout; a bailout of 2 lets |c| push it a little below n − 1.
          expect(ch.nu).toBeGreaterThan(ch.count - 1.5);
          expect(ch.nu).toBeLessThanOrEqual(ch.count + 1e-9);
        }
      }
    }
    expect(escaped).toBeGreaterThan(100);
    // z = 0 is the branch point of z^2.5: defined (0^p = 0), so the orbit of 0 is the orbit of c.
    const fromC = f(-0.6, 0.3).count;
    expect(f(0, 0).count).toBe(fromC === -1 ? -1 : fromC + 1);
    expect(Number.isFinite(f(0, 0).nu)).toBe(true);
  });
});
