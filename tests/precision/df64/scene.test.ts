import { supportOf as support } from '../../support/deepSupport.ts';
import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../../src/document/document.ts';
import { choosePrecision, df64MarginLog10 } from '../../../src/precision/choose.ts';
import { assemble } from '../../../src/shaders/assemble.ts';
import { chunkLibraries } from '../../../src/shaders/library.ts';
import { keyframeScene, type SceneSpec } from '../../../src/scene/sceneSpec.ts';
import { nagaAvailable, sceneNagaErrors } from '../../shaders/nagaGlsl.ts';

function scene(keyframe: Record<string, unknown>, width = 640, height = 360): SceneSpec {
  const parsed = parseDocument({ keyframes: [keyframe] });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return keyframeScene(parsed.doc.keyframes[0]!, { width, height });
}

const SEAHORSE_1E5 = ['-0.7436438870371587', '0.1318259042053120'] as const;
const mandel = support({ type: 'mandelbrot' });

describe('df64 precision choice', () => {
  it('a forced df64 is used where the fractal supports it, silently while it resolves the view', () => {
    const choice = choosePrecision('df64', mandel, SEAHORSE_1E5, '1e-5', 360);
    expect(choice).toMatchObject({ precision: 'df64', notices: [] });
    expect(
      choosePrecision('df64', support({ type: 'julia', power: 3 }), ['0', '0'], '1e-9', 360).precision,
    ).toBe('df64');
  });

  it('says when a forced df64 is too coarse for the view, with the margin', () => {
    // pub-seahorse-1e-14: pixels 2.8e-17 apart at |c| ≈ 0.74, below df64's ~1e-14 relative
    const deep = choosePrecision('df64', mandel, SEAHORSE_1E5, '1e-14', 360);
    expect(deep.precision).toBe('df64');
    expect(deep.notices.join(' ')).toMatch(/df64 is inadequate here: a pixel spans 0\.\d+ df64 steps/);
    expect(df64MarginLog10(['0', '0'], '1', 1)).toBeCloseTo(46 * Math.log10(2), 10);
  });

  it('falls back to float32 with a notice where df64 cannot go (Newton, non-integer Julia power)', () => {
    const newton = choosePrecision('df64', support({ type: 'newton' }), ['0', '0'], '2', 360);
    expect(newton.precision).toBe('f32');
    expect(newton.notices.join(' ')).toMatch(/df64 does not support this fractal.*newton.*; using float32/);
    const spec = scene({
      fractal: { type: 'julia', power: 2.5 },
      render: { method: 'complexPlot', center: ['0', '0'], scale: '1e-9', precision: 'df64' },
    });
    expect(spec.precision).toBe('f32');
    expect(spec.notices.join(' ')).toMatch(
      /float32 is inadequate.*df64 does not support this fractal \(perturbation needs an integer power/,
    );
  });

  // auto picks df64 only where it resolves the view and costs less than perturbation: shallow views stay
  // float32 whatever df64 costs, views beyond df64's reach get perturbation however cheap df64 is
  const cheaper = 0.5;
  const dearer = 2;
  it.each([
    ['auto', SEAHORSE_1E5, '1e-5', cheaper, 'df64'],
    ['auto', SEAHORSE_1E5, '1e-5', dearer, 'perturbation'],
    ['auto', ['-0.5', '0'], '2.5', cheaper, 'f32'],
    ['auto', SEAHORSE_1E5, '1e-14', cheaper, 'perturbation'],
    ['perturbation', SEAHORSE_1E5, '1e-5', cheaper, 'perturbation'],
  ] as const)('%s at %j, scale %s, df64 costing %s× perturbation: %s', (mode, center, scale, cost, want) => {
    expect(
      choosePrecision(mode, mandel, center, scale, 360, { df64CostPerPerturbation: cost }).precision,
    ).toBe(want);
  });

  it('auto picks df64 at pub-seahorse-1e-5 with the measured cost (this machine decides the default)', () => {
    expect(choosePrecision('auto', mandel, SEAHORSE_1E5, '1e-5', 360).precision).toBe('df64');
  });
});

const codeLines = (chunk: string): string[] =>
  (chunkLibraries.glsl[chunk] ?? '')
    .split('\n')
    .map((l) => l.trim())
    .filter((l) => l && !l.startsWith('//'));

describe('df64 scene programs', () => {
  const seahorse = (fractal: Record<string, unknown>, shader = 'smooth'): SceneSpec =>
    scene({
      fractal,
      shader: { type: shader },
      render: { method: 'complexPlot', center: SEAHORSE_1E5, scale: '1e-5', precision: 'df64' },
    });

  it('hold the df64 chunks and no float32 fractal, float32 mapping or perturbation code', () => {
    const spec = seahorse({ type: 'mandelbrot', iterations: 3000 });
    expect(spec.precision).toBe('df64');
    expect(spec.deep).toBeUndefined();
    expect(spec.notices).toEqual([]);
    for (const output of ['color', 'raw'] as const) {
      const program = assemble(chunkLibraries.glsl, { language: 'glsl', parts: spec.program![output] });
      expect(program.chunks).toContain('complex/df64');
      expect(program.chunks).toContain('fractal/mandelbrotDf64');
      expect(program.chunks).toContain('method/complexPlotDf64');
      for (const chunk of ['fractal/mandelbrot', 'fractal/escapeLoop', 'method/complexPlot', 'complex/math'])
        expect(program.chunks).not.toContain(chunk);
      expect(program.chunks.filter((c) => c.startsWith('deep/'))).toEqual([]);
      // lines only the float32 loop has (declarations like `int escapedAt = 0;` are shared)
      const df64Loop = new Set(codeLines('fractal/escapeDf64'));
      const f32Only = codeLines('fractal/escapeLoop').filter((l) => l.length > 20 && !df64Loop.has(l));
      expect(f32Only.length).toBeGreaterThan(5);
      for (const line of f32Only) expect(program.source).not.toContain(line);
      expect(program.source).not.toMatch(/perturb|orbitTexture|floatexp|texelFetch/i);
      expect(program.source).not.toContain('#slot');
      expect(program.uniforms.d_one).toBe(1);
    }
  });

  it('pass the center as hi/lo float pairs of the double', () => {
    const spec = seahorse({ type: 'mandelbrot' });
    const program = assemble(chunkLibraries.glsl, { language: 'glsl', parts: spec.program!.raw });
    const [reHi, reLo, imHi, imLo] = program.uniforms.r_centerDf as number[];
    expect(Math.fround(reHi!)).toBe(reHi);
    expect(Math.fround(reLo!)).toBe(reLo);
    expect(reHi! + reLo!).toBeCloseTo(Number(SEAHORSE_1E5[0]), 15);
    expect(Math.abs(reHi! + reLo! - Number(SEAHORSE_1E5[0]))).toBeLessThan(1e-15);
    expect(Math.abs(imHi! + imLo! - Number(SEAHORSE_1E5[1]))).toBeLessThan(1e-16);
    expect(reLo).not.toBe(0);
  });

  it('Julia with an orbit trap fills the trap slots inside the df64 loop', () => {
    const spec = seahorse({ type: 'julia', power: 3 }, 'orbitTrap');
    const program = assemble(chunkLibraries.glsl, { language: 'glsl', parts: spec.program!.color });
    expect(program.chunks).toContain('fractal/juliaDf64');
    expect(program.source.match(/ch\.trap = min\(ch\.trap, sqrt\(r2\)\);/g)).toHaveLength(2);
    expect(program.source).toContain('#define F_POWER 3');
    expect(program.uniforms.f_cDf).toHaveLength(4);
  });
});

describe.skipIf(!nagaAvailable)('df64 programs validate (naga)', () => {
  const variants: Record<string, Record<string, unknown>> = {
    'mandelbrot p2': { fractal: { type: 'mandelbrot' } },
    'mandelbrot p5 no periodicity': { fractal: { type: 'mandelbrot', power: 5, periodicity: false } },
    'julia p2': { fractal: { type: 'julia' } },
    'julia p4 trap': { fractal: { type: 'julia', power: 4 }, shader: { type: 'orbitTrap' } },
    'mandelbrot trap': { fractal: { type: 'mandelbrot' }, shader: { type: 'orbitTrap' } },
  };
  for (const [name, kf] of Object.entries(variants)) {
    it(name, () => {
      const spec = scene({
        ...kf,
        render: { method: 'complexPlot', center: ['0', '1'], scale: '1e-6', precision: 'df64' },
      });
      expect(spec.precision).toBe('df64');
      expect(sceneNagaErrors(spec, name)).toEqual([]);
    });
  }
});
