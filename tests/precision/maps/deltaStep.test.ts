import fc from 'fast-check';
import { afterEach, describe, expect, it, vi } from 'vitest';
import { pixelOffsetUnits } from '../../../src/core/pixelContract.ts';
import { formulaForm } from '../../../src/fractals/escape/formula/formula.ts';
import { referenceFor } from '../../../src/precision/maps/mapBla.ts';
import { notPerturbable } from '../../../src/precision/maps/mapExpr.ts';
import {
  compileDeltaStep,
  deltaStepSource,
  interpretDeltaStep,
  MAP_STATE,
  perturbMapPoint,
  pointLoopSource,
  type DeltaStep,
  type MapPointResult,
} from '../../../src/precision/maps/mapPerturbation.ts';
import { caseReferences, formulaCase } from '../../support/formulaCases.ts';
import { seededRandom } from '../../support/random.ts';

/**
 * The delta step as generated code (`compileDeltaStep`) against the interpreter of the same instructions: the
 * same delta for the same inputs, source made only of the generator's own words, and the interpreter where a
 * page forbids generated code.
 */

const FORMULAS = [
  '(abs(re(z)) + i*abs(im(z)))^2 + c',
  'conj(z)^2 + c',
  'z^2 + c',
  '(abs(re(z)) + i*im(z))^2 + c',
  '(re(z) - i*abs(im(z)))^2 + c',
  'abs(re(z^2)) + i*im(z^2) + c',
  '(abs(re(z)) + i*abs(im(z)))^5 - (0.5 - 0.25*i)*z + c',
  '-2.5*conj(z)^3 + 1e-7*i*z + c',
];

/** A random input with δ sometimes as large as Z, so that the sign cases of abs cross the fold. */
function inputs(random: () => number): Parameters<DeltaStep> {
  const value = () => (random() - 0.5) * 4;
  const delta = () => (random() - 0.5) * 10 ** (-30 * random()) * (random() < 0.3 ? 4 : 1);
  return [
    value(),
    value(),
    delta(),
    delta(),
    value(),
    value(),
    delta() * 1e-3,
    delta() * 1e-3,
    new Float64Array(2),
  ];
}

/** The two steps' deltas at `n` random inputs: equal (+0 and −0 alike), or both not finite. */
function compare(formula: string, n: number, random: () => number): void {
  for (const step of formulaForm(formula).formula.steps) {
    const generated = compileDeltaStep(step);
    const interpreted = interpretDeltaStep(step);
    for (let k = 0; k < n; k++) {
      const args = inputs(random);
      const mine: Parameters<DeltaStep> = [...args.slice(0, 8), new Float64Array(2)] as Parameters<DeltaStep>;
      generated(...args);
      interpreted(...mine);
      const [a, b] = [args[8], mine[8]];
      // non-finite either way is an escape either way (a dropped 0·∞ may leave NaN finite)
      const agree = (a[0] === b[0] && a[1] === b[1]) || !(isFinite(a[0]! + a[1]!) || isFinite(b[0]! + b[1]!));
      expect(agree, `${formula} at ${args.slice(0, 8).join(', ')}: ${a.join(', ')} vs ${b.join(', ')}`).toBe(
        true,
      );
    }
  }
}

/** Words generated source may hold: its template's and its variables. */
const WORDS = /^(?:return|function|deltaStep|const|Math|abs|out|zx|zy|dx|dy|cx|cy|dcx|dcy|t[0-9]+|e)$/;
const LOOP_WORDS = new RegExp(
  `${WORDS.source}|^(?:pointLoop|X|Y|last|levels|reach|maxiter|limit|result|let|for|if|else|break|switch|case|` +
    `Infinity|length|clz32|period|top0|top|dcNorm|m|wx|wy|phase|n|o|k|norm|tz|l|table|at|sx|trap|ex|ey|r2|count|` +
    `minR2|min|from|kept|cut|taken|decided|null|true|save)$`,
);

describe('generated delta steps', () => {
  afterEach(() => {
    vi.unstubAllGlobals();
  });

  it('give the delta of the interpreted instructions, across the folds too', () => {
    const random = seededRandom(17);
    for (const formula of FORMULAS) compare(formula, 2000, random);
  });

  it('drop what a delta does not need: no reference value is computed for its own sake', () => {
    const source = deltaStepSource(formulaForm('(abs(re(z)) + i*abs(im(z)))^2 + c').formula.steps[0]!)!;
    // |X| and |Y|, their two sign cases, the two sums 2|X| + δ, the product's parts and the sums with δc:
    // the reference's own square is never formed
    expect(source.match(/^const /gm)).toHaveLength(10);
    expect(source).not.toMatch(/zx \* zx|zy \* zy/);
    expect(source.slice(source.indexOf('{'))).not.toMatch(/\bc[xy]\b/);
  });

  it('are made of their own words for every formula of the grammar, and agree with the interpreter', () => {
    const grammar: fc.Arbitrary<string> = fc.letrec<{ e: string }>((tie) => ({
      e: fc.oneof(
        { depthSize: 'small', withCrossShrink: true },
        fc.constantFrom('z', 'c', 'i', '2', '0.25', '1e-3', '1e30', '-7'),
        fc.tuple(tie('e'), fc.constantFrom('+', '-', '*'), tie('e')).map(([a, op, b]) => `${a} ${op} ${b}`),
        fc.tuple(tie('e'), fc.integer({ min: 1, max: 9 })).map(([a, n]) => `(${a})^${n}`),
        tie('e').map((a) => `conj(${a})`),
        tie('e').map((a) => `abs(re(${a}))`),
        tie('e').map((a) => `im(${a})`),
        tie('e').map((a) => `-(${a})`),
      ),
    })).e;
    const random = seededRandom(5);
    let generated = 0;
    fc.assert(
      fc.property(grammar, (text) => {
        let steps;
        try {
          steps = formulaForm(`${text} + c`).formula.steps;
        } catch {
          // refused by the parser (its own test covers the messages)
          return;
        }
        if (notPerturbable(steps)) return;
        for (const step of steps) {
          const source = deltaStepSource(step);
          if (source === undefined) continue;
          generated++;
          for (const word of source.match(/[A-Za-z_][A-Za-z_0-9]*/g) ?? [])
            expect(word, `${word} in the step of ${text}`).toMatch(WORDS);
        }
        const loop = pointLoopSource(steps.map(compileDeltaStep));
        for (const word of loop?.match(/[A-Za-z_][A-Za-z_0-9]*/g) ?? [])
          expect(word, `${word} in the point loop of ${text}`).toMatch(LOOP_WORDS);
        compare(`${text} + c`, 4, random);
      }),
      { numRuns: 600, seed: 17 },
    );
    expect(generated).toBeGreaterThan(400);
  });

  it('fall back to the interpreter where constants fold beyond the double range', () => {
    // 1e30 to the 11th power overflows: no source form, and the interpreter still runs the step
    const step = formulaForm('(1e30)^11*z + c').formula.steps[0]!;
    expect(deltaStepSource(step)).toBeUndefined();
    const out = new Float64Array(2);
    compileDeltaStep(step)(0.5, 0, 1e-30, 0, 0, 0, 0, 0, out);
    expect(out[0]).toBe(Infinity);
  });

  it('interpret where the page forbids generated code (a content security policy)', () => {
    const refused: string[] = [];
    vi.stubGlobal('Function', function refuse(source: string) {
      refused.push(source);
      throw new EvalError('Refused to evaluate a string as JavaScript');
    });
    compare('(abs(re(z)) + i*abs(im(z)))^2 + c', 50, seededRandom(3));
    expect(refused.length).toBeGreaterThan(0);
  });
});

describe('generated point loops', () => {
  /** Every sample's result by the generated loop and by the plain loop (steps wrapped, so not inlined). */
  function both(id: string, withBla: boolean) {
    const c = formulaCase(id);
    const { steps, pixel, refs, center } = caseReferences(c);
    const deltas = steps.map(compileDeltaStep);
    const wrapped = deltas.map(
      (step): DeltaStep =>
        (...args) =>
          step(...args),
    );
    const run = (s: readonly DeltaStep[]) =>
      c.samples.map(({ i, j }) => {
        const [u, v] = pixelOffsetUnits(i, j, c.width, c.height, 1, 0);
        const ref = withBla ? referenceFor(refs, center, u * pixel, v * pixel) : refs.main;
        const result: MapPointResult = { count: -1, zx: 0, zy: 0, minR2: Infinity };
        // the state a raise of the limit continues from, kept alike by both loops
        const kept = new Float64Array(MAP_STATE);
        perturbMapPoint(
          s,
          ref.orbit,
          u * pixel,
          v * pixel,
          c.maxiter,
          c.bailout,
          result,
          withBla ? ref.bla : undefined,
          { from: null, kept },
        );
        const first = { ...result, kept: Array.from(kept) };
        // and continued from it at a doubled limit
        if (kept[0] !== 0)
          perturbMapPoint(
            s,
            ref.orbit,
            u * pixel,
            v * pixel,
            2 * c.maxiter,
            c.bailout,
            result,
            withBla ? ref.bla : undefined,
            {
              from: kept,
              kept: null,
            },
          );
        return { first, continued: { ...result } };
      });
    // the generated loop serves the generated steps; the wrapped ones have no source and take the plain loop
    expect(typeof pointLoopSource(deltas)).toBe('string');
    expect(pointLoopSource(wrapped)).toBeUndefined();
    return { inline: run(deltas), plain: run(wrapped) };
  }

  for (const id of ['bench-ship-1e-30', 'hybrid-1e-20', 'tricorn-1e-12'])
    it(`run the plain loop's arithmetic with the steps inline: ${id}`, () => {
      for (const withBla of [false, true]) {
        const { inline, plain } = both(id, withBla);
        expect(inline).toEqual(plain);
        // not a loop that ends at once: counts vary, and some pixels stay bounded or escape late
        expect(new Set(inline.map((r) => r.first.count)).size).toBeGreaterThan(20);
      }
    });
});
