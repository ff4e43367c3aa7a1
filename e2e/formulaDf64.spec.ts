import fc from 'fast-check';
import { expect, test } from '@playwright/test';
import { formulaForm } from '../src/fractals/escape/formula/formula.ts';
import { FORMULA_PRESETS } from '../src/fractals/escape/formula/presets.ts';
import { AUTO_F32_MARGIN, df64MarginLog10 } from '../src/precision/choose.ts';
import { compareCounts } from '../tests/support/compareCounts.ts';
import { df64MirrorAgreement, formulaCase, formulaCaseDocument } from '../tests/support/formulaCases.ts';
import { referenceCases, type ReferenceCase } from '../tests/support/referenceCases.ts';
import { callRender, float32s, openRenderPage } from './renderPageClient.ts';

/**
 * The formula fractal's generated df64 program on the browser's GPU path (ANGLE and SwiftShader compile what
 * the app runs): z² + c written so that the generator builds it gives the built-in df64 program's raw counts
 * on every shared reference view df64 resolves, Burning Ship, Tricorn and the hybrid meet the MPFR ground
 * truth where df64 resolves the view, a dividing map and the dynamical plane follow the CPU mirror, and
 * programs generated from random formulas compile.
 */

/** z² + c that the normal form does not recognize as the power map; its df64 operations are the built-in's. */
const SPELLED_MANDELBROT = 'z^2 + re(c) + i*im(c)';

type Fractal = Record<string, unknown>;

function viewDocument(
  view: { center: readonly string[]; scale: string; rotation?: number },
  fractal: Fractal,
  width: number,
  height: number,
  precision = 'df64',
) {
  return {
    settings: { width, height },
    keyframes: [
      {
        fractal,
        render: {
          method: 'complexPlot',
          center: view.center,
          scale: view.scale,
          rotation: view.rotation ?? 0,
          precision,
        },
      },
    ],
  };
}

function caseFractals(c: ReferenceCase): { builtIn: Fractal; formulas: Fractal[] } {
  const common = { iterations: c.maxiter, bailout: c.bailout };
  if (c.fractal === 'mandelbrot')
    return {
      builtIn: { type: 'mandelbrot', ...common },
      formulas: [SPELLED_MANDELBROT, 'z^2 + c'].map((formula) => ({ type: 'formula', formula, ...common })),
    };
  const fixed = [Number(c.c![0]), Number(c.c![1])];
  return {
    builtIn: { type: 'julia', c: fixed, ...common },
    formulas: [SPELLED_MANDELBROT, 'z*z + c'].map((formula) => ({
      type: 'formula',
      formula,
      plane: 'dynamical',
      c: fixed,
      ...common,
    })),
  };
}

async function raw(page: Parameters<typeof callRender>[0], doc: unknown) {
  const out = await callRender(page, 'raw', doc);
  if (!out.ok) throw new Error(out.error);
  return { ...out, counts: float32s(out.base64).filter((_, k) => k % 2 === 0) };
}

test.describe('formula in df64', () => {
  test.setTimeout(480_000);
  test.beforeEach(async ({ page }) => openRenderPage(page));

  test('z^2 + c gives the built-in df64 raw counts on every shared reference view in df64’s range', async ({
    page,
  }) => {
    const inRange = referenceCases().filter(
      (c) => df64MarginLog10(c.center, c.scale, c.height) >= Math.log10(AUTO_F32_MARGIN),
    );
    expect(inRange.map((c) => c.id)).toEqual(['pub-full', 'pub-julia', 'pub-seahorse-1e-5']);
    for (const c of inRange) {
      const { builtIn, formulas } = caseFractals(c);
      const theirs = await raw(page, viewDocument(c, builtIn, c.width, c.height));
      expect(theirs.precision).toBe('df64');
      for (const formula of formulas) {
        const mine = await raw(page, viewDocument(c, formula, c.width, c.height));
        expect(mine.precision, `${c.id} ${String(formula.formula)}`).toBe('df64');
        let differ = 0;
        mine.counts.forEach((v, k) => (differ += v === theirs.counts[k] ? 0 : 1));
        test.info().annotations.push({
          type: `${c.id} ${String(formula.formula)}`,
          description: `${differ} of ${mine.counts.length} differ; ${mine.renderMs.toFixed(0)} ms against the built-in's ${theirs.renderMs.toFixed(0)} ms`,
        });
        expect(differ, `${c.id} ${String(formula.formula)}`).toBe(0);
      }
      // real counts, not an all-bounded image
      expect(new Set(theirs.counts).size, c.id).toBeGreaterThan(20);
    }
  });

  test('Burning Ship, Tricorn and the hybrid against the MPFR ground truth in forced df64', async ({
    page,
  }) => {
    for (const id of [
      'ship-full',
      'tricorn-full',
      'hybrid-full',
      'tricorn-1e-4',
      'ship-1e-12',
      'tricorn-1e-12',
    ]) {
      const c = formulaCase(id);
      const out = await raw(page, formulaCaseDocument(c, 'df64'));
      expect(out.precision, id).toBe('df64');
      const stats = compareCounts(c.samples, (s) => out.counts[s.j * c.width + s.i]!);
      test.info().annotations.push({
        type: id,
        description: `exact ${stats.exact.toFixed(3)}, within one ${stats.within1.toFixed(3)}, flips ${stats.flips}, ${out.renderMs.toFixed(0)} ms`,
      });
      expect(stats.flips, id).toBe(0);
      if (id.endsWith('-1e-12')) {
        // past df64's reach by the precision rule: the notice says so
        expect(out.notices.join(' '), id).toMatch(
          /^df64 is inadequate here: a pixel spans 0\.\d+ df64 steps/,
        );
        continue;
      }
      expect(out.notices, id).toEqual([]);
      expect(stats.exact, id).toBeGreaterThanOrEqual(0.95);
      expect(stats.within1, id).toBeGreaterThanOrEqual(0.99);
    }
  });

  test('dividing maps, constants and the dynamical plane follow the CPU mirror of their df64 program', async ({
    page,
  }) => {
    const [width, height] = [48, 27];
    const cases = [
      { formula: 'z^2 / (z + 1) + c', plane: 'parameter', center: ['0.1', '-0.5'], scale: '1e-6' },
      {
        formula: '(z^2 + c) / (1 + 0.01*re(z))',
        plane: 'parameter',
        center: ['-0.75', '0.1'],
        scale: '1e-2',
      },
      { formula: FORMULA_PRESETS.tricorn!, plane: 'dynamical', center: ['-0.7', '-0.5'], scale: '3e-2' },
    ] as const;
    for (const k of cases) {
      const fixed = [-0.8, 0.156] as const;
      const fractal = { type: 'formula', formula: k.formula, plane: k.plane, c: fixed, iterations: 400 };
      const out = await raw(page, viewDocument(k, fractal, width, height));
      expect(out.precision, k.formula).toBe('df64');
      const { same, distinct } = df64MirrorAgreement(
        { ...k, c: fixed, maxiter: 400 },
        width,
        height,
        (i, j) => out.counts[j * width + i]!,
      );
      test.info().annotations.push({ type: k.formula, description: `${same} of ${width * height} agree` });
      expect(distinct, k.formula).toBeGreaterThan(5);
      // exact but for a last-bit tie or two: a compiler that sees a constant operand's value rewrites its
      // df64 products (the generator hides constants behind d_one), which moves many counts off the mirror
      expect(same / (width * height), k.formula).toBeGreaterThanOrEqual(0.995);
    }
  });

  test('df64 programs generated from random formulas compile in the browser', async ({ page }) => {
    const atom = fc.constantFrom('z', 'c', 'i', '2', '0.25', '1e-3', 're(z)', 'abs(im(z))');
    const formulaText: fc.Arbitrary<string> = fc.letrec<{ e: string }>((tie) => ({
      e: fc.oneof(
        { depthSize: 'small', withCrossShrink: true },
        atom,
        fc
          .tuple(tie('e'), fc.constantFrom('+', '-', '*', '/'), tie('e'))
          .map(([a, op, b]) => `${a} ${op} ${b}`),
        fc.tuple(tie('e'), fc.integer({ min: 1, max: 12 })).map(([a, n]) => `(${a})^${n}`),
        tie('e').map((a) => `conj(${a})`),
        tie('e').map((a) => `abs(re(${a}))`),
      ),
    })).e;
    const parses = (text: string) => {
      try {
        formulaForm(text);
        return true;
      } catch {
        return false;
      }
    };
    const texts = fc.sample(formulaText, { numRuns: 200, seed: 64 }).filter(parses);
    expect(texts.length).toBeGreaterThan(150);
    const failures: string[] = [];
    for (const [k, formula] of texts.entries()) {
      const fractal = { type: 'formula', formula, plane: k % 2 ? 'dynamical' : 'parameter', iterations: 8 };
      const out = await callRender(
        page,
        'raw',
        viewDocument({ center: ['0.1', '0.2'], scale: '1e-7' }, fractal, 2, 1),
      );
      if (!out.ok) failures.push(`${formula}: ${out.error}`);
      else if (out.precision !== 'df64') failures.push(`${formula}: drawn in ${out.precision}`);
    }
    expect(failures.join('\n')).toBe('');
  });
});
