import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../../src/document/document.ts';
import { df64Code } from '../../../src/fractals/escape/formula/df64.ts';
import { formulaDf64Map } from '../../../src/fractals/escape/formula/df64Mirror.ts';
import { formulaForm } from '../../../src/fractals/escape/formula/formula.ts';
import { FORMULA_PRESETS } from '../../../src/fractals/escape/formula/presets.ts';
import { df64MarginLog10, AUTO_F32_MARGIN } from '../../../src/precision/choose.ts';
import { df64Offset, df64Pixel, type Df64Params } from '../../../src/precision/df64/arithmetic.ts';
import { keyframeScene } from '../../../src/scene/sceneSpec.ts';
import { compareCounts } from '../../support/compareCounts.ts';
import { formulaCase, formulaCaseDocument, type FormulaCase } from '../../support/formulaCases.ts';
import { referenceCases } from '../../support/referenceCases.ts';
import { nagaAvailable, sceneNagaErrors } from '../../shaders/nagaGlsl.ts';
import { nagaWgslAvailable, tintAvailable, wgslErrors } from '../../shaders/nagaWgsl.ts';
import { programOf, wgslProgramOf } from '../../shaders/scenePrograms.ts';

/**
 * The formula fractal in df64: a program generated from the normal form, operation by operation on the
 * df64 chunk's functions. Its CPU mirror (`df64Mirror.ts`, the same lowering on `precision/df64/arithmetic.ts`)
 * gives the built-in df64 loop's channels for z² + c and the MPFR ground truth's counts where df64 resolves
 * the view; the scene uses it wherever df64 is asked for or `auto` picks it.
 */

/**
 * z² + c spelled so that the normal form does not find the power map (so the generator builds its program),
 * while its df64 operations are the built-in's: c is put back together from its parts exactly.
 */
const SPELLED_MANDELBROT = 'z^2 + re(c) + i*im(c)';

/** Maps with divisions of every kind, constants float32 cannot fold, and a real-valued step. */
const STIFF = {
  overflowingFold: '1e30*1e30*z^2 + c',
  byZero: 'z^2/0 + c',
  byComplex: 'z^2/(z + 1e30*1e30*i) + c',
  realByComplex: 're(z)/(z + 1) + z^2 + c',
  complexByReal: '(z^3 + c)/(1 + abs(re(z)))',
  realByReal: 'im(z)/(1 + re(z)*re(z)) + z^2 + c',
  realResult: 'abs(re(z))^2 + im(z)*im(z) + re(c)',
};

function keyframe(fractal: Record<string, unknown>, render: Record<string, unknown>, shader = 'smooth') {
  return {
    fractal: { type: 'formula', ...fractal },
    render: { method: 'complexPlot', ...render },
    shader: { type: shader },
  };
}

/** A generated call with the languages' spellings made one: vector types and the uniform access. */
function unspell(call: string): string {
  return call
    .replace(/\bvec([24])f\b/g, 'vec$1')
    .replace(/\bu\.d_one\b/g, 'd_one')
    .replace(/\s+/g, ' ');
}

/**
 * The df64 programs the validators read: every preset, z² + c spelled out and the stiff maps, on both planes,
 * with and without an orbit trap (4 keyframes a formula).
 */
function validatedKeyframes(): { name: string; keyframe: Record<string, unknown> }[] {
  const render = { center: ['-1.7', '0.01'], scale: '1e-7', precision: 'df64' };
  const formulas = { ...FORMULA_PRESETS, spelled: SPELLED_MANDELBROT, ...STIFF };
  const out = Object.entries(formulas).flatMap(([name, formula]) =>
    ['parameter', 'dynamical'].flatMap((plane) =>
      ['smooth', 'orbitTrap'].map((shader) => ({
        name: `${name} ${plane} ${shader}`,
        keyframe: keyframe({ formula, plane }, render, shader),
      })),
    ),
  );
  expect(out).toHaveLength(4 * Object.keys(formulas).length);
  return out;
}

/** The generated step function of an assembled df64 program. */
function stepOf(source: string): string {
  const start = source.indexOf('vec4 formulaDf64Step0(');
  expect(start).toBeGreaterThan(0);
  return source.slice(start, source.indexOf('#define DF64_STEP', start));
}

function sceneOf(k: Record<string, unknown>, width = 640, height = 360) {
  const parsed = parseDocument({ keyframes: [k] });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return keyframeScene(parsed.doc.keyframes[0]!, { width, height });
}

/** The generated program's df64 counts at a formula case's samples, by the CPU mirror. */
function mirrorStats(c: FormulaCase) {
  const params: Df64Params = {
    plane: 'parameter',
    power: 2,
    map: formulaDf64Map(formulaForm(c.formula)),
    maxiter: c.maxiter,
    bailout: c.bailout,
    periodicity: formulaForm(c.formula).formula.steps.length === 1,
  };
  return compareCounts(
    c.samples,
    (s) => df64Pixel(params, c.center, df64Offset(s.i, s.j, c.width, c.height, c.scale)).count,
  );
}

describe('generated df64 programs', () => {
  it('z^2 + c written out goes through the generator, and its operations are the built-in loop’s', () => {
    const form = formulaForm(SPELLED_MANDELBROT);
    expect(form.power).toBe(0);
    const ops = df64Code(form.formula.steps[0]!).code.map((ins) => ins.op.op);
    // c from its parts (exact), z squared by cdfSqr, one cdfAdd: nothing else runs
    expect(ops.filter((op) => !['re', 'im', 'const', 'imaginary'].includes(op))).toEqual([
      'parts',
      'sqr',
      'add',
    ]);
    const render = { center: ['-0.74', '0.13'], scale: '1e-6', precision: 'df64' };
    const spelled = programOf(keyframe({ formula: SPELLED_MANDELBROT }, render), 'raw');
    expect(spelled.chunks).toContain('fractal/formulaDf64');
    expect(spelled.chunks).not.toContain('fractal/mandelbrotDf64');
    // z^2 + c itself is the built-in map, whose own df64 program draws it
    expect(programOf(keyframe({ formula: 'z^2 + c' }, render), 'raw').chunks).toContain(
      'fractal/mandelbrotDf64',
    );
  });

  it('z^2 + c gives the built-in df64 channels on every shared reference case in df64’s range', () => {
    let compared = 0;
    for (const c of referenceCases()) {
      if (df64MarginLog10(c.center, c.scale, c.height) < Math.log10(AUTO_F32_MARGIN)) continue;
      const dynamical = c.fractal === 'julia';
      const fixed = dynamical ? ([Number(c.c![0]), Number(c.c![1])] as const) : undefined;
      const common = {
        plane: dynamical ? 'dynamical' : 'parameter',
        power: 2,
        maxiter: c.maxiter,
        bailout: c.bailout,
        periodicity: true,
        trap: true,
        ...(fixed ? { c: fixed } : {}),
      } as const;
      const map = formulaDf64Map(formulaForm(SPELLED_MANDELBROT));
      for (const s of c.samples) {
        const offset = df64Offset(s.i, s.j, c.width, c.height, c.scale, c.rotation ?? 0);
        const builtIn = df64Pixel(common, c.center, offset);
        expect(df64Pixel({ ...common, map }, c.center, offset), `${c.id} (${s.i}, ${s.j})`).toEqual(builtIn);
        compared++;
      }
    }
    // pub-full, pub-julia and pub-seahorse-1e-5
    expect(compared).toBe(600);
  });

  it('hold only what the formula needs: the division helpers only where it divides', () => {
    const render = { center: ['-1.7', '0.01'], scale: '1e-7', precision: 'df64' };
    const ship = programOf(keyframe({ formula: FORMULA_PRESETS.burningShip }, render), 'raw');
    expect(ship.chunks).toEqual([
      'common/header',
      'complex/df64',
      'fractal/escapeDf64',
      'fractal/formulaDf64',
      'method/complexPlotDf64',
    ]);
    // the product by i is exact, so the step has no df64 product for it: two abs, one square, one sum
    const step = stepOf(ship.source);
    expect(step).not.toMatch(/df64Mul|cdfMul|df64Add/);
    expect(step.match(/cdfSqr|cdfAdd|\? -/g)).toEqual(['? -', '? -', 'cdfSqr', 'cdfAdd']);
    const spelled = programOf(keyframe({ formula: 'c + (i*abs(im(z)) + abs(re(z)))^2' }, render), 'raw');
    expect(spelled.source).toBe(ship.source);
    const cubic = programOf(keyframe({ formula: 'z^3 + 0.5*z + c' }, render), 'raw');
    expect(stepOf(cubic.source)).toMatch(/cdfMul/);
    expect(cubic.chunks).not.toContain('complex/df64Div');
  });

  it('a forced df64 draws a formula with the generated program; auto picks it on a hardware GPU only', () => {
    const c = formulaCase('tricorn-1e-4');
    const forced = sceneOf(formulaCaseDocument(c, 'df64').keyframes[0]!);
    expect(forced.precision).toBe('df64');
    expect(forced.notices).toEqual([]);
    expect(forced.program?.raw.some((p) => p.chunks.includes('fractal/formulaDf64'))).toBe(true);
    // auto, the GPU taken as hardware until a renderer reports one: df64 resolves this view
    expect(sceneOf(formulaCaseDocument(c).keyframes[0]!).precision).toBe('df64');
    // on a software rasterizer double deltas on the CPU are faster
    const parsed = parseDocument(formulaCaseDocument(c));
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    const software = keyframeScene(
      parsed.doc.keyframes[0]!,
      { width: c.width, height: c.height },
      { softwareGl: true, renderer: 'SwiftShader' },
    );
    expect(software.precision).toBe('perturbation-f64');
  });

  it('a map perturbation cannot take (division, the dynamical plane) goes to df64 in auto where df64 resolves the view', () => {
    const software = { softwareGl: true, renderer: 'SwiftShader' };
    for (const fractal of [
      { formula: 'z^2 / (z + 1) + c' },
      { formula: FORMULA_PRESETS.tricorn, plane: 'dynamical', c: [-0.1, 0.65] },
    ]) {
      const at = (scale: string) => {
        const parsed = parseDocument({ keyframes: [keyframe(fractal, { center: ['-0.2', '0.3'], scale })] });
        if (!parsed.ok) throw new Error(parsed.errors.join('; '));
        // on a software rasterizer too: no deltas run for such a map, so df64 is the only way past float32
        return keyframeScene(parsed.doc.keyframes[0]!, { width: 64, height: 36 }, software);
      };
      const shallow = at('1e-7');
      expect(shallow.precision, fractal.formula).toBe('df64');
      expect(shallow.notices).toEqual([]);
      expect(shallow.program?.raw.some((p) => p.chunks.includes('fractal/formulaDf64'))).toBe(true);
      const deep = at('1e-13');
      expect(deep.precision).toBe('f32');
      expect(deep.notices.join(' ')).toMatch(
        /^float32 is inadequate here.*; this formula cannot be perturbed: /,
      );
    }
  });

  it('has a WGSL twin: the same operations in the same order, the division helpers only where it divides', () => {
    const render = { center: ['-1.7', '0.01'], scale: '1e-7', precision: 'df64' };
    const glslStep = (source: string) => stepOf(source).replace(/\s+/g, ' ');
    const wgslStep = (source: string) => {
      const start = source.indexOf('fn formulaDf64Step0(');
      expect(start).toBeGreaterThan(0);
      return source.slice(start, source.indexOf('fn df64Step(', start)).replace(/\s+/g, ' ');
    };
    // the calls of each step, in order, with their operands: the languages differ only in how they spell
    // types, declarations and selections
    const calls = (step: string) => step.match(/\b(?:cdf|df64)[A-Z][A-Za-z]*\([^;]*/g) ?? [];
    for (const formula of [FORMULA_PRESETS.burningShip!, 'z^3 + 0.5*z + c', ...Object.values(STIFF)]) {
      const k = keyframe({ formula }, render);
      const glsl = programOf(k, 'raw');
      const wgsl = wgslProgramOf(k, 'raw');
      expect(wgsl.chunks, formula).toEqual(glsl.chunks);
      expect(calls(wgslStep(wgsl.source)).map(unspell), formula).toEqual(
        calls(glslStep(glsl.source)).map(unspell),
      );
    }
    const ship = wgslProgramOf(keyframe({ formula: FORMULA_PRESETS.burningShip }, render), 'raw');
    expect(ship.chunks).not.toContain('complex/df64Div');
    expect(ship.source).toContain('select(');
    const divides = wgslProgramOf(keyframe({ formula: 'z^2 / (z + 1) + c' }, render), 'raw');
    expect(divides.chunks).toContain('complex/df64Div');
    expect(divides.source).toContain('fn cdfDiv(');
    // a hybrid picks its step by the loop's iteration number
    const hybrid = wgslProgramOf(keyframe({ formula: FORMULA_PRESETS.mandelbrotBurningShip }, render), 'raw');
    expect(hybrid.source).toContain('z = df64Step(z, c, n);');
    expect(hybrid.source).toMatch(/let k: i32 = \(n - 1\) % \d;/);
  });

  it('the orbit trap channel is computed in df64 as in float32', () => {
    const render = { center: ['-0.5', '0'], scale: '3', precision: 'df64' };
    const smooth = programOf(keyframe({ formula: FORMULA_PRESETS.tricorn }, render), 'raw');
    const trap = programOf(keyframe({ formula: FORMULA_PRESETS.tricorn }, render, 'orbitTrap'), 'raw');
    expect(smooth.source).not.toContain('ch.trap = min');
    expect(trap.source).toContain('ch.trap = min');
    const center = ['-0.5', '0'] as const;
    const map = formulaDf64Map(formulaForm(FORMULA_PRESETS.tricorn!));
    const params = { plane: 'parameter', power: 2, map, maxiter: 200, bailout: 2, trap: true } as const;
    const out = df64Pixel(params, center, df64Offset(100, 60, 320, 180, '3'));
    expect(out.trap).toBeGreaterThan(0);
    expect(out.trap).toBeLessThan(2);
  });

  it.skipIf(!nagaAvailable)(
    'validate with naga: every preset, the hybrid and stiff maps, both planes, with and without an orbit trap',
    () => {
      const failures: string[] = [];
      for (const { name, keyframe: k } of validatedKeyframes()) {
        const spec = sceneOf(k, 64, 36);
        expect(spec.precision, name).toBe('df64');
        failures.push(...sceneNagaErrors(spec, name));
      }
      expect(failures.join('\n')).toBe('');
    },
  );
});

for (const tool of ['naga', 'tint'] as const)
  describe.skipIf(!(tool === 'naga' ? nagaWgslAvailable : tintAvailable))(
    `${tool} validates the WGSL`,
    () => {
      it(
        'every preset, the hybrid and stiff maps, both planes, with and without an orbit trap',
        { timeout: 600_000 },
        () => {
          const failures: string[] = [];
          for (const { name, keyframe: k } of validatedKeyframes()) {
            const program = wgslProgramOf(k, 'raw');
            // a preset that is a built-in map (z² + c) is drawn by that map's own df64 program
            expect(program.chunks, name).toContain('fractal/escapeDf64');
            const error = wgslErrors(program.source, name, tool);
            if (error) failures.push(error);
          }
          expect(failures.join('\n')).toBe('');
        },
      );
    },
  );

describe('df64 formulas against the MPFR ground truth (CPU mirror)', () => {
  for (const id of ['ship-full', 'tricorn-full', 'hybrid-full', 'tricorn-1e-4', 'ship-1e-12'])
    it(`${id}: no flips, ≥ 95 % exact, ≥ 99 % within one`, () => {
      const stats = mirrorStats(formulaCase(id));
      expect(stats.flips, id).toBe(0);
      expect(stats.exact, id).toBeGreaterThanOrEqual(0.95);
      expect(stats.within1, id).toBeGreaterThanOrEqual(0.99);
    });

  it('at 1e-12 a forced df64 says it is inadequate; Tricorn there misses the accuracy budget', () => {
    for (const id of ['ship-1e-12', 'tricorn-1e-12']) {
      const spec = sceneOf(formulaCaseDocument(formulaCase(id), 'df64').keyframes[0]!);
      expect(spec.precision, id).toBe('df64');
      expect(spec.notices.join(' '), id).toMatch(
        /^df64 is inadequate here: a pixel spans 0\.\d+ df64 steps \(needs ≥ 16\), so counts are wrong; perturbation reaches deeper$/,
      );
    }
    const tricorn = mirrorStats(formulaCase('tricorn-1e-12'));
    expect(tricorn.flips).toBe(0);
    expect(tricorn.exact).toBeLessThan(0.95);
  });
});

describe('df64 formulas on stiff cases', () => {
  const run = (formula: string, center: readonly [string, string], scale: string, maxiter = 1000) => {
    const map = formulaDf64Map(formulaForm(formula));
    const params = { plane: 'parameter', power: 2, map, maxiter, bailout: 2, trap: true } as const;
    return Array.from({ length: 16 }, (_, k) =>
      df64Pixel(params, center, df64Offset(k % 4, Math.floor(k / 4), 4, 4, scale)),
    );
  };

  it('a huge power overflows to an escape with finite channels, never NaN', () => {
    for (const out of run('((((z^64)^64)^64)^64)^64 + c', ['1.5', '0.5'], '0.1')) {
      expect(out.count).toBe(2);
      for (const v of Object.values(out)) expect(Number.isFinite(v)).toBe(true);
    }
  });

  it('division by zero and by a df64 near zero escape or stay bounded, never loop on NaN', () => {
    // z = 0 at the first step: 1/z is a division by zero (0 for a complex divisor, as float32 cdiv gives)
    for (const out of run('1/z + c', ['0.3', '0.2'], '1e-9')) {
      expect(out.count).toBeGreaterThanOrEqual(-1);
      for (const v of Object.values(out)) expect(Number.isFinite(v)).toBe(true);
    }
    // a real divisor of zero: inf or NaN, which the loop counts as an escape at once
    for (const out of run('z^2/re(z) + c', ['0.3', '0.2'], '1e-9')) {
      expect(out.count).toBe(1);
      expect(Number.isFinite(out.nu)).toBe(true);
    }
    // divisors of 1e-30 and 1e30: the scaled complex division keeps |b|² inside float32
    const tiny = run('(z^2 + c) / (1e-30 + 1e-30*i) * 1e-30', ['0.3', '0.2'], '1e-9', 50);
    const plain = run('(z^2 + c) * (0.5 - 0.5*i)', ['0.3', '0.2'], '1e-9', 50);
    expect(tiny.map((o) => o.count)).toEqual(plain.map((o) => o.count));
    const huge = run('(z^2 + c) / (1e30 + 1e30*i) * 1e30', ['0.3', '0.2'], '1e-9', 50);
    expect(huge.map((o) => o.count)).toEqual(plain.map((o) => o.count));
  });
});
