import type { GMPFunctions } from 'gmp-wasm';
import { beforeAll, describe, expect, it } from 'vitest';
import { gmpReferenceOrbit, type GmpArithmetic } from './orbitGmp.ts';
import { loadGmp } from '../tests/support/gmp.ts';
import { agreement } from './orbitTask.ts';
import { pixelGeometry } from '../src/precision/pipeline/view.ts';
import {
  referenceOrbit,
  ZERO_EXP,
  type OrbitArrays,
  type OrbitRequest,
} from '../src/precision/orbit/referenceOrbit.ts';
import { referenceCase, SEAHORSE } from '../tests/support/referenceCases.ts';

/**
 * The gmp-wasm engines that `bench/orbit.ts` times against BigInt must compute the same orbit, or the
 * comparison means nothing: mpz runs the same fixed point (points equal to the last bit of the double
 * conversion), MPFR rounds differently (points equal to ~2^-50 until chaos parts the orbits).
 */
let gmp: GMPFunctions;
beforeAll(async () => {
  gmp = await loadGmp();
});

function bitsAt(center: readonly [string, string], scale: string): number {
  return pixelGeometry({ center, scale, rotation: 0, width: 640, height: 360 }).bits;
}

function expectSame(a: OrbitArrays, b: OrbitArrays, tolerance: number) {
  const r = agreement(a, b);
  expect(r.lengths[1]).toBe(r.lengths[0]);
  expect(r.partsAt).toBe(-1);
  expect(r.maxRel).toBeLessThanOrEqual(tolerance);
}

const TOLERANCE: Record<GmpArithmetic, number> = { mpz: 2 ** -52, mpfr: 2 ** -50 };

describe('gmp-wasm reference orbits equal the BigInt ones', () => {
  const m41 = referenceCase('pub-m41-1e-50');
  const requests: Record<string, OrbitRequest> = {
    'pub-m41-1e-50 (escapes at 407)': {
      plane: 'parameter',
      power: 2,
      center: m41.center,
      maxiter: m41.maxiter,
      bailout: m41.bailout,
      bits: bitsAt(m41.center, m41.scale),
    },
    'seahorse at a 1e-300 view, 3000 iterations': {
      plane: 'parameter',
      power: 2,
      center: SEAHORSE,
      maxiter: 3000,
      bailout: 2,
      bits: bitsAt(SEAHORSE, '1e-300'),
    },
    'multibrot power 3': {
      plane: 'parameter',
      power: 3,
      center: ['-0.1', '0.8'],
      maxiter: 500,
      bailout: 2,
      bits: 200,
    },
  };
  for (const [name, request] of Object.entries(requests))
    for (const arithmetic of ['mpz', 'mpfr'] as const)
      it(`${name}, ${arithmetic}`, () => {
        const big = referenceOrbit(request);
        const orbit = gmpReferenceOrbit(gmp, request, arithmetic);
        expectSame(big.main, orbit.main, TOLERANCE[arithmetic]);
        expect(orbit.rebase).toBe(orbit.main);
        // Z_0 = 0 is stored as an exact zero by both
        expect([orbit.main.mx[0], orbit.main.my[0], orbit.main.e[0]]).toEqual([0, 0, ZERO_EXP]);
      });

  it('a Julia orbit and its rebasing (critical) orbit, both arithmetics', () => {
    const julia = referenceCase('pub-julia');
    const request: OrbitRequest = {
      plane: 'dynamical',
      power: 2,
      center: ['0.1', '-0.2'],
      c: [Number(julia.c![0]), Number(julia.c![1])],
      maxiter: 300,
      bailout: 2,
      bits: 128,
    };
    const big = referenceOrbit(request);
    for (const arithmetic of ['mpz', 'mpfr'] as const) {
      const orbit = gmpReferenceOrbit(gmp, request, arithmetic);
      expectSame(big.main, orbit.main, TOLERANCE[arithmetic]);
      expectSame(big.rebase, orbit.rebase, TOLERANCE[arithmetic]);
    }
  });

  it('the MPFR orbit parts from the fixed-point one where 119 bits run out, not before', () => {
    // seahorse at 1e-14 (119 bits): the two roundings part after ~8000 iterations (bench/orbit.md)
    const request: OrbitRequest = {
      plane: 'parameter',
      power: 2,
      center: SEAHORSE,
      maxiter: 10_000,
      bailout: 2,
      bits: bitsAt(SEAHORSE, '1e-14'),
    };
    const r = agreement(referenceOrbit(request).main, gmpReferenceOrbit(gmp, request, 'mpfr').main);
    expect(r.partsAt).toBeGreaterThan(5000);
    expect(r.maxRel).toBeLessThanOrEqual(2 ** -50);
    // the same fixed point on GMP integers never parts
    const z = agreement(referenceOrbit(request).main, gmpReferenceOrbit(gmp, request, 'mpz').main);
    expect(z.partsAt).toBe(-1);
  });
});
