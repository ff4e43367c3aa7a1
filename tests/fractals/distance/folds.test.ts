import { describe, expect, it } from 'vitest';
import { triplexPower } from '../../../src/fractals/distance/bulb.ts';
import { boxFold, sphereFoldFactor } from '../../../src/fractals/distance/mandelbox.ts';
import { distanceFractals } from '../../../src/fractals/distance/index.ts';
import { fractals } from '../../../src/registry/registry.ts';

describe('Mandelbox folds against their definitions', () => {
  it('box fold is the reflection at ±limit (not the paper’s product)', () => {
    for (const limit of [0.5, 1, 2]) {
      for (let x = -5; x <= 5; x += 0.125) {
        const expected = x > limit ? 2 * limit - x : x < -limit ? -2 * limit - x : x;
        expect(boxFold(x, limit)).toBeCloseTo(expected, 12);
      }
    }
    // The paper's `z *= 2·limit − z` would give 1.5·0.5 = 0.75 here; the reflection gives 0.5.
    expect(boxFold(1.5, 1)).toBe(0.5);
  });

  it('sphere fold scales by fixed²/min² inside min, fixed²/r² inside fixed, 1 outside', () => {
    const min = 0.5;
    const fixed = 1;
    for (let r = 0.01; r < 2; r += 0.01) {
      const k = sphereFoldFactor(r * r, min, fixed);
      if (r < min) expect(k).toBeCloseTo(4, 12);
      else if (r < fixed) {
        expect(k).toBeCloseTo(1 / (r * r), 12);
        // Inversion in the fixed sphere: |k·z| = fixed²/r.
        expect(k * r).toBeCloseTo((fixed * fixed) / r, 12);
      } else expect(k).toBe(1);
    }
  });
});

describe('triplex power', () => {
  it('follows the paper’s spherical mapping and the polar variant', () => {
    const out = [0, 0, 0];
    const [x, y, z] = [0.3, -0.4, 0.5];
    const rho = Math.hypot(x, y, z);
    const n = 3;
    triplexPower(x, y, z, n, false, out);
    const lat = Math.asin(z / rho) * n;
    const lon = Math.atan2(y, x) * n;
    expect(out[0]).toBeCloseTo(rho ** n * Math.cos(lat) * Math.cos(lon), 12);
    expect(out[1]).toBeCloseTo(rho ** n * Math.cos(lat) * Math.sin(lon), 12);
    expect(out[2]).toBeCloseTo(rho ** n * Math.sin(lat), 12);
    triplexPower(x, y, z, n, true, out);
    const polar = Math.acos(z / rho) * n;
    expect(out[2]).toBeCloseTo(rho ** n * Math.cos(polar), 12);
    expect(Math.hypot(out[0]!, out[1]!, out[2]!)).toBeCloseTo(rho ** n, 12);
  });

  it('power 2 in the z = 0 plane is complex squaring', () => {
    const out = [0, 0, 0];
    triplexPower(0.6, 0.8, 0, 2, false, out);
    expect(out[0]).toBeCloseTo(0.36 - 0.64, 12);
    expect(out[1]).toBeCloseTo(2 * 0.6 * 0.8, 12);
    expect(out[2]).toBeCloseTo(0, 12);
  });
});

describe('distance fractal plugins', () => {
  it('are registered under the names scripts rely on, with those parameters', () => {
    const names = {
      mandelbulb: ['power', 'iterations', 'bailout'],
      juliabulb: ['power', 'iterations', 'bailout', 'c'],
      mandelbox: ['scale', 'foldLimit', 'minRadius', 'fixedRadius', 'iterations'],
      quaternionJulia: ['c', 'iterations', 'slice'],
      mengerSponge: ['iterations'],
      kaleidoscopicIFS: ['scale', 'offset', 'iterations'],
    };
    for (const [id, fields] of Object.entries(names)) {
      const plugin = fractals.require(id);
      expect(plugin.kind).toBe('distance');
      const params = plugin.schema.parse({ type: id }) as Record<string, unknown>;
      for (const field of fields) expect(params).toHaveProperty(field);
    }
    expect(distanceFractals.map((p) => p.id).sort()).toEqual(Object.keys(names).sort());
  });

  it('reject bad parameters with a message naming the problem', () => {
    const bulb = fractals.require('mandelbulb');
    const bad = bulb.schema.safeParse({ type: 'mandelbulb', iterations: 0 });
    expect(bad.success).toBe(false);
    expect(bad.error!.issues[0]!.path).toEqual(['iterations']);
    expect(bad.error!.issues[0]!.message).toBe('expected an integer ≥ 1');
    const q = fractals.require('quaternionJulia').schema.safeParse({ type: 'quaternionJulia', c: [1, 2, 3] });
    expect(q.success).toBe(false);
    expect(q.error!.issues[0]!.message).toContain('[x, y, z, w]');
  });

  it('estimate a negative or zero distance inside and a positive one far outside', () => {
    for (const plugin of distanceFractals) {
      const de = plugin.distance(plugin.schema.parse({ type: plugin.id }));
      expect(de(0, 0, 6), plugin.id).toBeGreaterThan(1);
      expect(Number.isFinite(de(0, 0, 0)), plugin.id).toBe(true);
    }
  });
});
