import { describe, expect, it } from 'vitest';
import { quickTwoSum, twoProd, twoSqr, twoSum } from '../../src/precision/df64/arithmetic.ts';
import { df64Refusal } from '../../src/renderers/df64Check.ts';
import {
  DF64_CASES,
  DF64_OPERATIONS,
  df64CaseData,
  df64Expected,
  df64SelfTestProgram,
  judgeDf64,
} from '../../src/renderers/webgpu/df64SelfTest.ts';
import { nagaWgslAvailable, tintAvailable, wgslErrors } from '../shaders/nagaWgsl.ts';

const f = Math.fround;

/** What an adapter that computes every float32 operation exactly rounded, fusing nothing, reads back. */
const faithful = (): Float32Array => Float32Array.from(DF64_CASES.flatMap(df64Expected));

describe('the df64 self-test’s cases and exact results', () => {
  it('the error-free transforms’ results are exact: hi + lo is the double sum or product, lo ≠ 0', () => {
    for (const c of DF64_CASES) {
      expect(Math.abs(c.a)).toBeGreaterThanOrEqual(Math.abs(c.b));
      const [s, e, p, pe, q, qe, t, te] = df64Expected(c);
      // the double sum is exact: nothing of b is lost in a + b
      expect(c.a + c.b - c.a).toBe(c.b);
      expect(s! + e!).toBe(c.a + c.b);
      expect(p! + pe!).toBe(c.a * c.b);
      expect(q! + qe!).toBe(c.a * c.a);
      expect([t, te]).toEqual([s, e]);
      for (const v of [s, e, p, pe, q, qe]) expect(f(v!)).toBe(v);
      // a compiler that folds an error term to 0 cannot pass
      for (const v of [e, pe, qe]) expect(v).not.toBe(0);
    }
  });

  it('the CPU mirror of the shader’s transforms gives those exact results (it fuses nothing)', () => {
    for (const c of DF64_CASES) {
      const expected = df64Expected(c);
      expect([...twoSum(c.a, c.b), ...twoProd(c.a, c.b), ...twoSqr(c.a), ...quickTwoSum(c.a, c.b)]).toEqual(
        expected.slice(0, 8),
      );
    }
  });

  it('the chain stays finite and keeps a low part float32 alone would not', () => {
    for (const c of DF64_CASES) {
      const z = df64Expected(c).slice(12, 16);
      expect(z.every(Number.isFinite)).toBe(true);
      expect(Math.hypot(z[0]!, z[2]!)).toBeLessThan(2);
      expect(z[1]).not.toBe(0);
    }
  });

  it('lays the cases out as the shader reads them: two vec4f each', () => {
    const data = df64CaseData();
    expect(data.length).toBe(DF64_CASES.length * 8);
    const c = DF64_CASES[1]!;
    expect([...data.subarray(8, 16)]).toEqual([c.a, c.b, 0, 0, ...c.x, ...c.y]);
    expect(DF64_OPERATIONS.reduce((n, [, width]) => n + width, 0)).toBe(16);
  });
});

describe('judging the read-back results', () => {
  it('exact results pass', () => {
    expect(judgeDf64(faithful())).toEqual({ passed: true });
    // a zero's sign is no lost error term
    const results = faithful();
    results[12] = results[12] === 0 ? -0 : results[12]!;
    expect(judgeDf64(results).passed).toBe(true);
  });

  it('a compiler that folds (a + b) − a into b fails at two-sum, naming it and the case', () => {
    const results = faithful();
    for (let k = 0; k < DF64_CASES.length; k++) {
      results[16 * k + 1] = 0;
      results[16 * k + 7] = 0;
    }
    const check = judgeDf64(results);
    expect(check).toMatchObject({ passed: false, failed: 'twoSum' });
    expect(!check.passed && check.detail).toMatch(/^case 1: got \([^)]*, 0\.00000000\), expected \(/);
    expect(!check.passed && df64Refusal(check)).toMatch(
      /^webgpu failed its df64 self-test on this adapter: twoSum/,
    );
  });

  it('names the first operation that differs: a product, the chain', () => {
    const product = faithful();
    product[16 * 3 + 3] = f(product[16 * 3 + 3]! * (1 + 2 ** -20));
    expect(judgeDf64(product)).toMatchObject({ passed: false, failed: 'twoProd', detail: /^case 4: / });
    const chain = faithful();
    chain[16 * 2 + 13] = 0;
    expect(judgeDf64(chain)).toMatchObject({ passed: false, failed: 'a df64 multiply-add chain (z² + c)' });
    const nan = faithful();
    nan[16 * 4 + 8] = NaN;
    expect(judgeDf64(nan)).toMatchObject({ passed: false, failed: 'df64Add' });
  });
});

describe('the self-test module', () => {
  const program = df64SelfTestProgram();

  it('is the df64 chunk and the test’s entry point, no fractal or coloring', () => {
    expect(program.chunks).toEqual(['common/header', 'complex/df64', 'complex/df64SelfTest']);
    expect(program.source).toContain('@compute @workgroup_size(1)');
    expect(program.source).not.toMatch(/@fragment|fn fractal|fn coloring|f_iterations/);
    expect(program.uniforms).toEqual({ d_one: 1 });
  });

  it.skipIf(!nagaWgslAvailable)('naga validates it', () => {
    expect(wgslErrors(program.source, 'df64 self-test')).toBeUndefined();
  });

  it.skipIf(!tintAvailable)('tint (the browser compiler) accepts it', () => {
    expect(wgslErrors(program.source, 'df64 self-test', 'tint')).toBeUndefined();
  });
});
