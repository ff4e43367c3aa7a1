import { describe, expect, it } from 'vitest';
import { colorings, fractals } from '../../src/registry/registry.ts';
import { chunkLibraries } from '../../src/shaders/library.ts';
import { nagaWgslAvailable, tintAvailable, wgslErrors } from './nagaWgsl.ts';
import { DEFINE_VARIANTS, gpuCombinations, wgslProgramOf } from './scenePrograms.ts';

/** Every escape-time fractal × coloring: the scenes the WebGPU complex plot draws. */
const escapeCombinations = () =>
  gpuCombinations().filter((c) => {
    const coloring = colorings.require((c.keyframe.shader as { type: string }).type);
    return coloring.appliesTo.includes('escape');
  });

/** Code lines of a WGSL chunk (comments, blank lines and directives dropped), to look for in a module. */
function codeLines(chunk: string): string[] {
  const text = chunkLibraries.wgsl[chunk];
  if (text === undefined) throw new Error(`no WGSL chunk ${chunk}`);
  return text
    .split('\n')
    .map((l) => l.trim())
    .filter((l) => l && !l.startsWith('//') && !l.startsWith('#'));
}

describe('WGSL twins', () => {
  it('every GLSL chunk an escape-time scene uses has a WGSL twin', () => {
    const used = new Set(
      escapeCombinations().flatMap(({ keyframe }) =>
        (['color', 'raw'] as const).flatMap((o) => wgslProgramOf(keyframe, o).chunks),
      ),
    );
    expect(used.size).toBeGreaterThan(15);
    expect([...used].filter((chunk) => !(chunk in chunkLibraries.glsl))).toEqual([]);
  });

  it('a module carries no preprocessor line and declares each uniform once, in one struct', () => {
    const program = wgslProgramOf({ fractal: { type: 'newton' }, shader: { type: 'root' } });
    expect(program.source).not.toMatch(/^\s*#/m);
    expect(program.source.match(/^struct Uniforms \{/gm)).toHaveLength(1);
    expect(program.source).toContain('@group(0) @binding(0) var<uniform> u: Uniforms;');
    const names = program.uniformDecls!.map((d) => d.name);
    expect(new Set(names).size).toBe(names.length);
    // array sizes from defines are written as numbers
    expect(program.uniformDecls!.find((d) => d.name === 'f_roots')?.type).toMatch(/^array<vec4f, \d+>$/);
    // every uniform a part sets is declared (the renderer packs exactly these)
    for (const name of Object.keys(program.uniforms)) expect(names, name).toContain(name);
  });
});

describe('WGSL pruning', () => {
  const julia = wgslProgramOf({ fractal: { type: 'julia' }, shader: { type: 'smooth' } });

  it('the Julia + smooth module lists only its own chunks', () => {
    expect(julia.chunks).toEqual([
      'common/header',
      'complex/math',
      'fractal/escapeLoop',
      'fractal/julia',
      'coloring/palette',
      'coloring/fit',
      'coloring/smooth',
      'method/complexPlot',
    ]);
  });

  it('the Julia + smooth source has no Newton, orbit-trap, ray-march or deep code', () => {
    for (const pattern of [
      /newton/i,
      /march/i,
      /ch\.trap\s*=/,
      /min\(ch\.trap/,
      /f_roots?\b/,
      /\bd_\w+/,
      /Delta|perturb/,
    ])
      expect(julia.source).not.toMatch(pattern);
    for (const line of [...codeLines('channel/trapInit'), ...codeLines('channel/trapStep')])
      expect(julia.source).not.toContain(line);
    expect(julia.source.match(/fn coloring\(/g)).toHaveLength(1);
    expect(julia.source).not.toMatch(/pcg|hsv2rgb|iterationFraction/);
    // the integer power 2 leaves only its own step: the other branches were decided at assembly
    expect(julia.source).not.toMatch(/cpowf\(w|cpowi\(w/);
  });

  it('conditionals are decided from the defines: unrolled without a trap, step by step with one', () => {
    const plain = wgslProgramOf({ fractal: { type: 'mandelbrot' }, shader: { type: 'smooth' } });
    const trapped = wgslProgramOf({ fractal: { type: 'mandelbrot' }, shader: { type: 'orbitTrap' } });
    expect(plain.source).toContain('let z4 = escapeStep(z3, c, n + 4);');
    expect(plain.source).toContain('q * (q + xq)'); // interior check on
    expect(trapped.source).not.toContain('z4');
    expect(trapped.source).not.toContain('q * (q + xq)');
    const fractalBody = trapped.source.slice(trapped.source.indexOf('fn fractal('));
    for (const line of codeLines('channel/trapStep')) expect(fractalBody).toContain(line);
    const noPeriodicity = wgslProgramOf({
      fractal: { type: 'mandelbrot', periodicity: false },
      shader: { type: 'smooth' },
    });
    expect(noPeriodicity.source).not.toContain('saved');
  });

  it('the raw module brings no coloring', () => {
    const raw = wgslProgramOf({ fractal: { type: 'mandelbrot' }, shader: { type: 'random' } }, 'raw');
    expect(raw.chunks.filter((c) => c.startsWith('coloring/'))).toEqual([]);
    expect(raw.source).not.toContain('coloring(');
    expect(raw.uniformDecls!.map((d) => d.name).filter((n) => n.startsWith('c_'))).toEqual([]);
  });
});

describe.skipIf(!nagaWgslAvailable)('naga validates every assembled WGSL module', () => {
  it('reports a broken module, naming the culprit', () => {
    const program = wgslProgramOf({ fractal: { type: 'julia' }, shader: { type: 'smooth' } });
    const error = wgslErrors(`${program.source}fn broken() -> f32 { return undeclaredName; }\n`, 'broken');
    expect(error).toContain('undeclaredName');
  });

  it('every escape-time fractal × coloring, color and raw output, and the define variants', () => {
    const combos = escapeCombinations();
    expect(combos.length).toBeGreaterThanOrEqual(20);
    const failures: string[] = [];
    for (const { name, keyframe } of combos)
      for (const output of ['color', 'raw'] as const) {
        const error = wgslErrors(wgslProgramOf(keyframe, output).source, `${name} ${output}`);
        if (error) failures.push(error);
      }
    const colorIds = [...new Set(combos.map((c) => (c.keyframe.shader as { type: string }).type))];
    for (const variant of DEFINE_VARIANTS)
      for (const type of colorIds) {
        const error = wgslErrors(
          wgslProgramOf({ ...variant, shader: { type } }).source,
          `${JSON.stringify(variant)} ${type}`,
        );
        if (error) failures.push(error);
      }
    expect(failures.join('\n')).toBe('');
  });

  it('every ray-marched fractal × surface coloring, and the lighting variants', () => {
    const distance = gpuCombinations().filter(
      (c) => fractals.require((c.keyframe.fractal as { type: string }).type).kind === 'distance',
    );
    const ids = fractals
      .all()
      .filter((f) => f.kind === 'distance')
      .map((f) => f.id);
    expect(distance.map((c) => (c.keyframe.fractal as { type: string }).type).sort()).toEqual(
      [...ids].sort(),
    );
    const variants: Record<string, unknown>[] = [
      ...distance.map((c) => c.keyframe),
      { fractal: { type: 'mandelbulb', mapping: 'polar' }, shader: { type: 'surface' } },
      { fractal: { type: 'kaleidoscopicIFS', symmetry: 'octahedral' }, shader: { type: 'surface' } },
      { fractal: { type: 'mandelbulb' }, shader: { type: 'surface', colorBy: 'iteration', fog: 0.5 } },
      {
        fractal: { type: 'mandelbox' },
        shader: { type: 'surface', colorBy: 'solid', lights: [], shadows: false, ambientOcclusion: 0 },
      },
    ];
    const failures: string[] = [];
    for (const keyframe of variants)
      for (const output of ['color', 'raw'] as const) {
        const name = `${JSON.stringify(keyframe)} ${output}`;
        const error = wgslErrors(
          wgslProgramOf({ ...keyframe, render: { method: 'rayMarch' } }, output).source,
          name,
        );
        if (error) failures.push(error);
      }
    expect(failures.join('\n')).toBe('');
  });

  it('the full-screen vertex stage validates', () => {
    expect(wgslErrors(chunkLibraries.wgsl['common/fullScreen']!, 'fullScreen')).toBeUndefined();
  });
});

describe.skipIf(!tintAvailable)('tint (the browser’s compiler) accepts them too', () => {
  it('every escape-time fractal × coloring, color output', () => {
    const failures = escapeCombinations().flatMap(({ name, keyframe }) => {
      const error = wgslErrors(wgslProgramOf(keyframe).source, name, 'tint');
      return error ? [error] : [];
    });
    expect(failures.join('\n')).toBe('');
  });
});

/** The deep views' WGSL modules: GPU float32 deltas (plain and extended exponents) and their coloring. */
const DEEP_VIEWS: readonly Record<string, unknown>[] = [
  { fractal: { type: 'mandelbrot', iterations: 500 }, scale: '1e-14', shader: 'smooth' },
  { fractal: { type: 'mandelbrot', iterations: 500 }, scale: '1e-50', shader: 'orbitTrap' },
  { fractal: { type: 'mandelbrot', iterations: 500, power: 3 }, scale: '1e-20', shader: 'smooth' },
  { fractal: { type: 'mandelbrot', iterations: 500, power: 3 }, scale: '1e-60', shader: 'smooth' },
  { fractal: { type: 'julia', iterations: 500 }, scale: '1e-14', shader: 'orbitTrap' },
  { fractal: { type: 'julia', iterations: 500 }, scale: '1e-50', shader: 'smooth' },
];

function deepKeyframe(view: Record<string, unknown>): Record<string, unknown> {
  return {
    fractal: view.fractal,
    shader: { type: view.shader },
    render: { method: 'complexPlot', precision: 'perturbation', center: ['-0.75', '0.1'], scale: view.scale },
  };
}

describe('deep WGSL modules', () => {
  it('a deep raw module is one compute pass over storage buffers, with the delta type of its depth', () => {
    const plain = wgslProgramOf(deepKeyframe(DEEP_VIEWS[0]!), 'raw');
    const extended = wgslProgramOf(deepKeyframe(DEEP_VIEWS[1]!), 'raw');
    expect(plain.source).toContain('alias Delta = vec2f;');
    expect(plain.source).not.toMatch(/\bFE\b|fe_norm/);
    expect(extended.source).toContain('alias Delta = FE;');
    expect(extended.source).toContain('fn fe_norm(');
    for (const program of [plain, extended]) {
      expect(program.source).toContain('@compute @workgroup_size(8, 8)');
      expect(program.source).toContain('var<storage, read> d_orbit: array<vec4f>');
      expect(program.source).not.toMatch(/^\s*#/m);
      expect(program.source).not.toMatch(/@fragment|coloring\(/);
    }
  });

  it.skipIf(!nagaWgslAvailable)('naga validates every deep raw and color module', () => {
    const failures: string[] = [];
    for (const view of DEEP_VIEWS)
      for (const output of ['raw', 'kept', 'color'] as const) {
        const name = `${JSON.stringify(view)} ${output}`;
        const error = wgslErrors(wgslProgramOf(deepKeyframe(view), output).source, name);
        if (error) failures.push(error);
      }
    expect(failures.join('\n')).toBe('');
  });

  it.skipIf(!tintAvailable)('tint (the browser compiler) accepts every deep raw and color module', () => {
    const failures: string[] = [];
    for (const view of DEEP_VIEWS)
      for (const output of ['raw', 'kept', 'color'] as const) {
        const name = `${JSON.stringify(view)} ${output}`;
        const error = wgslErrors(wgslProgramOf(deepKeyframe(view), output).source, name, 'tint');
        if (error) failures.push(error);
      }
    expect(failures.join('\n')).toBe('');
  });

  it.skipIf(!nagaWgslAvailable)('naga reports a broken deep module', () => {
    const source = wgslProgramOf(deepKeyframe(DEEP_VIEWS[1]!), 'raw').source.replace(
      'return FE(m * fe_pow2(-k), e + k);',
      'return FE(m * fe_pow2(-k), e + kk);',
    );
    expect(wgslErrors(source, 'broken deep')).toContain('kk');
  });
});

/** The df64 views' WGSL modules (float-float arithmetic, drawn where the adapter passed the self-test). */
const DF64_VIEWS: Readonly<Record<string, Record<string, unknown>>> = {
  'mandelbrot p2 smooth': { fractal: { type: 'mandelbrot' } },
  'mandelbrot p5 no periodicity': { fractal: { type: 'mandelbrot', power: 5, periodicity: false } },
  'mandelbrot p2 trap': { fractal: { type: 'mandelbrot' }, shader: { type: 'orbitTrap' } },
  'julia p2 smooth': { fractal: { type: 'julia' } },
  'julia p4 trap': { fractal: { type: 'julia', power: 4 }, shader: { type: 'orbitTrap' } },
  'julia p3 random': { fractal: { type: 'julia', power: 3 }, shader: { type: 'random' } },
};

function df64Keyframe(keyframe: Record<string, unknown>): Record<string, unknown> {
  const render = {
    method: 'complexPlot',
    precision: 'df64',
    center: ['-0.7436438870371587', '0.13182590420531'],
  };
  return { shader: { type: 'smooth' }, ...keyframe, render: { ...render, scale: '1e-10' } };
}

describe('df64 WGSL modules', () => {
  const mandelbrot = wgslProgramOf(df64Keyframe(DF64_VIEWS['mandelbrot p2 smooth']!));

  it('a df64 module holds the df64 chunks and no float32 fractal, mapping or deep code', () => {
    for (const output of ['color', 'raw'] as const) {
      const program = wgslProgramOf(df64Keyframe(DF64_VIEWS['julia p4 trap']!), output);
      expect(program.chunks).toEqual(
        expect.arrayContaining([
          'complex/df64',
          'fractal/escapeDf64',
          'fractal/juliaDf64',
          'method/complexPlotDf64',
        ]),
      );
      for (const chunk of ['fractal/julia', 'fractal/escapeLoop', 'method/complexPlot', 'complex/math'])
        expect(program.chunks).not.toContain(chunk);
      expect(program.chunks.filter((c) => c.startsWith('deep/'))).toEqual([]);
      expect(program.source).not.toMatch(/^\s*#/m);
      expect(program.source).not.toMatch(/fn fractal\(|fn escapeStep|Delta|perturb/);
      expect(program.uniformDecls!.map((d) => d.name)).toEqual(
        expect.arrayContaining(['d_one', 'r_centerDf', 'f_cDf']),
      );
      for (const name of Object.keys(program.uniforms))
        expect(
          program.uniformDecls!.map((d) => d.name),
          name,
        ).toContain(name);
    }
    // the interior check in df64, and each error-free transform through the runtime `one`
    expect(mandelbrot.source).toContain('df64Less(df64Mul(q, df64Add(q, xq)), 0.25 * y2)');
    expect(mandelbrot.source.match(/\* u\.d_one/g)).toHaveLength(3);
  });

  it('a float32 module holds no df64 code', () => {
    for (const keyframe of [
      { fractal: { type: 'mandelbrot' }, shader: { type: 'smooth' } },
      { fractal: { type: 'julia', power: 4 }, shader: { type: 'orbitTrap' } },
    ]) {
      const program = wgslProgramOf(keyframe);
      expect(program.chunks.filter((c) => /Df64|df64/.test(c))).toEqual([]);
      expect(program.source).not.toMatch(/twoSum|twoProd|cdf\w+\(|d_one|fractalDf64/);
    }
  });

  it.skipIf(!nagaWgslAvailable)('naga validates every df64 module, color and raw', () => {
    const failures: string[] = [];
    for (const [name, keyframe] of Object.entries(DF64_VIEWS))
      for (const output of ['color', 'raw'] as const) {
        const error = wgslErrors(
          wgslProgramOf(df64Keyframe(keyframe), output).source,
          `df64 ${name} ${output}`,
        );
        if (error) failures.push(error);
      }
    expect(failures.join('\n')).toBe('');
  });

  it.skipIf(!tintAvailable)('tint (the browser compiler) accepts every df64 module, color and raw', () => {
    const failures: string[] = [];
    for (const [name, keyframe] of Object.entries(DF64_VIEWS))
      for (const output of ['color', 'raw'] as const) {
        const source = wgslProgramOf(df64Keyframe(keyframe), output).source;
        const error = wgslErrors(source, `df64 ${name} ${output}`, 'tint');
        if (error) failures.push(error);
      }
    expect(failures.join('\n')).toBe('');
  });

  it.skipIf(!nagaWgslAvailable)('naga reports a broken df64 module', () => {
    const source = mandelbrot.source.replace('let bb = s * u.d_one - a;', 'let bb = s * u.d_one - aa;');
    expect(source).not.toBe(mandelbrot.source);
    expect(wgslErrors(source, 'broken df64')).toContain('aa');
  });
});
