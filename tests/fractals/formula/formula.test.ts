import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../../src/document/document.ts';
import { formula, formulaForm } from '../../../src/fractals/escape/formula/formula.ts';
import { FORMULA_PRESETS } from '../../../src/fractals/escape/formula/presets.ts';
import { mandelbrot } from '../../../src/fractals/escape/mandelbrot.ts';
import { decodeShareHash, encodeShareHash } from '../../../src/document/shareUrl.ts';
import { keyframeScene } from '../../../src/scene/sceneSpec.ts';
import { assemble, ShaderAssemblyError } from '../../../src/shaders/assemble.ts';
import { chunkLibraries } from '../../../src/shaders/library.ts';
import { fractalReference } from '../../support/fractalReference.ts';
import { nagaAvailable, nagaErrors } from '../../shaders/nagaGlsl.ts';
import { programOf } from '../../shaders/scenePrograms.ts';

const problems = (fractal: Record<string, unknown>): readonly string[] => {
  const parsed = parseDocument({ keyframes: [{ fractal: { type: 'formula', ...fractal } }] });
  return parsed.ok ? [] : parsed.errors;
};

/** An independent escape loop of a real map (x, y) ↦ step(x, y) + c, for counts to compare with. */
function directCounts(
  step: (x: number, y: number) => [number, number],
  iterations: number,
): (cx: number, cy: number) => number {
  return (cx, cy) => {
    let x = 0;
    let y = 0;
    for (let n = 1; n <= iterations; n++) {
      [x, y] = step(x, y);
      x += cx;
      y += cy;
      if (x * x + y * y > 4) return n;
    }
    return -1;
  };
}

/** The CPU reference of a formula document (its fields over the defaults). */
const formulaReference = (fields: Record<string, unknown>) => {
  // at the fixed limit formulas defaulted to before auto: a reference takes a resolved limit
  const params: { type: string; [field: string]: unknown } = { iterations: 1000, ...fields, type: 'formula' };
  return fractalReference(params);
};

const grid = (f: (x: number, y: number) => void) => {
  for (let j = 0; j < 60; j++) for (let i = 0; i < 80; i++) f(-2.2 + (3.2 * i) / 80, -1.6 + (3.2 * j) / 60);
};

describe('formula documents', () => {
  it('the minimal document parses with the defaults', () => {
    const parsed = parseDocument({
      keyframes: [{ fractal: { type: 'formula', iterations: 500, bailout: 4 } }],
    });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    expect(parsed.doc.keyframes[0]!.fractal).toEqual({
      type: 'formula',
      formula: 'z^2 + c',
      plane: 'parameter',
      c: [-0.8, 0.156],
      iterations: 500,
      bailout: 4,
      periodicity: true,
    });
  });

  it('a bad formula is refused with its field and column', () => {
    expect(problems({ formula: 'z^2 +)' })).toEqual([
      'keyframes[0].fractal.formula: unexpected ")" at column 6',
    ]);
    expect(problems({ formula: '(z^2 + c' })).toEqual([
      'keyframes[0].fractal.formula: expected ")" before the end at column 9',
    ]);
    expect(problems({ formula: 'z^2 + c; ; z' })).toEqual([
      'keyframes[0].fractal.formula: empty step after ";" at column 10',
    ]);
    expect(problems({ formula: 'x'.repeat(100_000) })[0]).toBe(
      'keyframes[0].fractal.formula: longer than 1000 characters at column 1001',
    );
    expect(problems({ formula: 42 })).toEqual([
      'keyframes[0].fractal.formula: expected a formula such as "z^2 + c"',
    ]);
  });

  it('a share link carries the formula', () => {
    const parsed = parseDocument({
      keyframes: [
        { fractal: { type: 'formula', formula: FORMULA_PRESETS.mandelbrotBurningShip, iterations: 321 } },
      ],
    });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    const back = decodeShareHash(encodeShareHash(parsed.doc));
    if (!back.ok) throw new Error(back.errors.join('; '));
    expect(back.doc.keyframes[0]!.fractal).toEqual(parsed.doc.keyframes[0]!.fractal);
  });

  it('names what is wrong: unknown names, abs of a complex, exponents, numbers, nesting', () => {
    const message = (text: string) => {
      try {
        formulaForm(text);
        return 'accepted';
      } catch (error) {
        return (error as Error).message;
      }
    };
    expect(message('sin(z) + c')).toBe(
      'unknown name "sin" (expected z, c, i, re, im, abs or conj) at column 1',
    );
    expect(message('abs(z)^2 + c')).toBe('abs() takes a real argument, such as re(z) or im(z) at column 5');
    expect(message('z^65 + c')).toBe('exponent 65 is not between 1 and 64 at column 3');
    expect(message('z^0.5 + c')).toBe(
      'expected an integer exponent 1 to 64 after "^", found "0.5" at column 3',
    );
    expect(message('z^2^2')).toBe('a power of a power needs parentheses, as in (z^2)^3 at column 4');
    expect(message('1e31*z')).toBe('number 1e31 is larger than 1e30 at column 1');
    expect(message(`${'('.repeat(25)}z${')'.repeat(25)}`)).toBe('nested deeper than 24 levels at column 25');
    expect(message('z; '.repeat(8) + 'z')).toBe('more than 8 steps at column 25');
    expect(message('z # c')).toBe('unexpected "#" at column 3');
    expect(message('z\u0000')).toBe('unexpected U+0000 at column 2');
  });
});

describe('normal form', () => {
  it('one map, however it is written', () => {
    const key = formulaForm('z^2 + c').key;
    for (const text of ['c + z*z', '(z)^2 + 1*c + 0', 'z^2 + c; z^2 + c', '--z^2 + c', 'conj(conj(z))^2 + c'])
      expect(formulaForm(text).key, text).toBe(key);
    expect(formulaForm('z^2 + c').power).toBe(2);
    expect(formulaForm('z^7 + c').power).toBe(7);
    expect(formulaForm('z^2 + 2*c').power).toBe(0);
    expect(formulaForm(FORMULA_PRESETS.burningShip!).power).toBe(0);
    expect(formulaForm('abs(-re(z))').key).toBe(formulaForm('abs(re(z))').key);
    expect(formulaForm('2*3*z + i*i').key).toBe('((-1) + (6 * z))');
  });

  it('the growth exponent of each step, for smooth counts', () => {
    expect(formulaForm('z^3 * z^2 + c').degrees).toEqual([5]);
    expect(formulaForm('z^2 + c; z^3 + c').degrees).toEqual([2, 3]);
    expect(formulaForm('z + c').degrees).toEqual([2]);
  });
});

describe('formula CPU references', () => {
  it('z^2 + c is the built-in Mandelbrot: same program, same references, same deep map', () => {
    const doc = { type: 'formula', formula: 'c + z*z', iterations: 300, bailout: 2 };
    const mine = formulaReference(doc);
    const builtInDoc: { type: string; [field: string]: unknown } = { type: 'mandelbrot', iterations: 300 };
    const theirs = fractalReference(builtInDoc);
    grid((x, y) => expect(mine(x, y)).toEqual(theirs(x, y)));
    const params = formula.schema.parse(doc);
    const builtIn = mandelbrot.schema.parse({ type: 'mandelbrot', iterations: 300, bailout: 2 });
    expect(formula.shader(params, { needs: [] })).toEqual(mandelbrot.shader(builtIn, { needs: [] }));
    const deep = formula.deep!(params);
    if (typeof deep === 'string') throw new Error(deep);
    expect(deep.map).toEqual({ plane: 'parameter', power: 2, iterations: 300, bailout: 2 });
  });

  it('z^3 + c on the dynamical plane is the built-in Julia map', () => {
    const params = formula.schema.parse({
      type: 'formula',
      formula: 'z^3 + c',
      plane: 'dynamical',
      c: [0.4, 0.2],
      iterations: 1000,
    });
    const deep = formula.deep!(params);
    if (typeof deep === 'string') throw new Error(deep);
    expect(deep.map).toEqual({ plane: 'dynamical', power: 3, c: [0.4, 0.2], iterations: 1000, bailout: 2 });
  });

  it('Burning Ship and Tricorn count as direct loops of their real maps', () => {
    const ship = formulaReference({ formula: FORMULA_PRESETS.burningShip, iterations: 200 });
    const tricorn = formulaReference({ formula: FORMULA_PRESETS.tricorn, iterations: 200 });
    const shipDirect = directCounts((x, y) => [x * x - y * y, 2 * Math.abs(x * y)], 200);
    const tricornDirect = directCounts((x, y) => [x * x - y * y, -2 * x * y], 200);
    let escaped = 0;
    grid((x, y) => {
      expect(ship(x, y).count).toBe(shipDirect(x, y));
      expect(tricorn(x, y).count).toBe(tricornDirect(x, y));
      if (ship(x, y).count > 0) escaped++;
    });
    expect(escaped).toBeGreaterThan(1000);
    // the two maps differ: a formula reference that ignored its formula would pass one of them only
    expect(ship(-1.75, -0.03).count).not.toBe(tricorn(-1.75, -0.03).count);
  });

  it('a hybrid applies its steps in turn', () => {
    const hybrid = formulaReference({ formula: 'z^2 + c; conj(z)^2 + c', iterations: 100 });
    const direct = (cx: number, cy: number) => {
      let x = 0;
      let y = 0;
      for (let n = 1; n <= 100; n++) {
        [x, y] = n % 2 === 1 ? [x * x - y * y + cx, 2 * x * y + cy] : [x * x - y * y + cx, -2 * x * y + cy];
        if (x * x + y * y > 4) return n;
      }
      return -1;
    };
    grid((x, y) => expect(hybrid(x, y).count).toBe(direct(x, y)));
  });

  it('the dynamical plane starts at the point and tests it', () => {
    const at = formulaReference({ formula: 'conj(z)^2 + c', plane: 'dynamical', c: [-0.2, 0.1] });
    expect(at(3, 0).count).toBe(0);
    expect(at(0, 0).count).toBe(-1);
    let bounded = 0;
    grid((px, py) => {
      let x = px;
      let y = py;
      let count = x * x + y * y > 4 ? 0 : -1;
      for (let n = 1; n <= 1000 && count < 0; n++) {
        [x, y] = [x * x - y * y - 0.2, -2 * x * y + 0.1];
        if (x * x + y * y > 4) count = n;
      }
      if (count < 0) bounded++;
      expect(at(px, py).count).toBe(count);
    });
    expect(bounded).toBeGreaterThan(50);
  });

  it('other maps are perturbed as opcodes on the CPU and drawn in df64; division and the dynamical plane are not perturbed', () => {
    const ship = formula.deep!(
      formula.schema.parse({ type: 'formula', formula: FORMULA_PRESETS.burningShip, iterations: 1000 }),
    );
    if (typeof ship === 'string' || typeof ship.map === 'string') throw new Error(String(ship));
    expect(ship.map.steps).toEqual(formulaForm(FORMULA_PRESETS.burningShip!).formula.steps);
    // and drawn in df64 by the program generated from the same steps
    expect(ship.df64?.({ needs: [] }).chunks).toContain('fractal/formulaDf64');
    const divides = formula.deep!(
      formula.schema.parse({ type: 'formula', formula: 'z^2 / (z + 1) + c', iterations: 1000 }),
    );
    if (typeof divides === 'string') throw new Error(divides);
    expect(divides.map).toBe(
      'this formula cannot be perturbed: perturbation takes sums, products and powers, not division',
    );
    const julia = formula.deep!(
      formula.schema.parse({
        type: 'formula',
        formula: FORMULA_PRESETS.tricorn,
        plane: 'dynamical',
        iterations: 1000,
      }),
    );
    if (typeof julia === 'string') throw new Error(julia);
    expect(julia.map).toBe(
      'this formula cannot be perturbed: perturbation of a formula takes the parameter plane',
    );
    // neither is perturbed, but both are drawn in df64
    for (const support of [divides, julia])
      expect(support.df64?.({ needs: [] }).chunks).toContain('fractal/formulaDf64');
    expect(divides.df64?.({ needs: [] }).chunks).toContain('complex/df64Div');
    expect(julia.df64?.({ needs: [] }).uniforms).toHaveProperty('f_cDf');
  });

  it('auto past float32: double deltas for an opcode map, and a notice where a formula cannot be perturbed', () => {
    const scene = (fractal: Record<string, unknown>) => {
      const parsed = parseDocument({
        keyframes: [
          {
            fractal: { type: 'formula', ...fractal },
            render: { method: 'complexPlot', center: ['-1.7', '0.01'], scale: '1e-12' },
          },
        ],
      });
      if (!parsed.ok) throw new Error(parsed.errors.join('; '));
      return keyframeScene(parsed.doc.keyframes[0]!, { width: 64, height: 36 });
    };
    const ship = scene({ formula: FORMULA_PRESETS.burningShip });
    expect(ship.precision).toBe('perturbation-f64');
    expect(ship.deep?.deltas).toBe('double');
    expect(ship.deep?.steps).toHaveLength(1);
    expect(ship.program?.raw).toEqual([]);
    const divides = scene({ formula: 'z^2 / (z + 1) + c' });
    expect(divides.precision).toBe('f32');
    expect(divides.notices.join(' ')).toMatch(/float32 is inadequate here.*this formula cannot be perturbed/);
  });
});

describe('generated programs', () => {
  it('hold only what the formula needs, and are the same for one normal form', () => {
    const ship = programOf({ fractal: { type: 'formula', formula: FORMULA_PRESETS.burningShip } }, 'raw');
    expect(ship.chunks).toContain('fractal/formula');
    expect(ship.chunks).not.toContain('complex/math');
    expect(ship.source).toContain('abs(');
    const spelled = programOf(
      { fractal: { type: 'formula', formula: 'c + (i*abs(im(z)) + abs(re(z)))^2' } },
      'raw',
    );
    expect(spelled.source).toBe(ship.source);
    const divides = programOf({ fractal: { type: 'formula', formula: 'z^2 / (z + 1) + c' } }, 'raw');
    expect(divides.chunks).toContain('complex/math');
  });

  it('the assembler takes generated chunk text from the part in its language, and refuses two texts for one name', () => {
    const part = (glsl: string, wgsl = 'fn x() -> f32 { return 1.0; }') => ({
      chunks: ['gen/x'],
      generatedChunks: { 'gen/x': { glsl, wgsl } },
      uniforms: {},
    });
    const program = assemble(chunkLibraries.glsl, {
      language: 'glsl',
      parts: [part('float x() { return 1.0; }')],
    });
    expect(program.source).toContain('float x() { return 1.0; }');
    expect(program.source).not.toContain('fn x()');
    const wgsl = assemble(chunkLibraries.wgsl, {
      language: 'wgsl',
      parts: [part('float x() { return 1.0; }')],
    });
    expect(wgsl.source).toContain('fn x() -> f32 { return 1.0; }');
    expect(wgsl.source).not.toContain('float x()');
    expect(() =>
      assemble(chunkLibraries.glsl, { language: 'glsl', parts: [part('float a;'), part('float b;')] }),
    ).toThrow(new ShaderAssemblyError('generated chunk gen/x given two texts'));
    // one GLSL text, two WGSL ones: only the WGSL assembly has a conflict
    const twice = [part('float a;', 'const a = 1.0;'), part('float a;', 'const a = 2.0;')];
    expect(assemble(chunkLibraries.glsl, { language: 'glsl', parts: twice }).source).toContain('float a;');
    expect(() => assemble(chunkLibraries.wgsl, { language: 'wgsl', parts: twice })).toThrow(
      new ShaderAssemblyError('generated chunk gen/x given two texts'),
    );
  });

  it.skipIf(!nagaAvailable)(
    'validate with naga: every preset, both planes, with and without an orbit trap',
    () => {
      const failures: string[] = [];
      for (const [name, text] of Object.entries(FORMULA_PRESETS)) {
        for (const plane of ['parameter', 'dynamical'])
          for (const shader of ['smooth', 'orbitTrap']) {
            const keyframe = { fractal: { type: 'formula', formula: text, plane }, shader: { type: shader } };
            const error = nagaErrors(programOf(keyframe).source, `${name} ${plane} ${shader}`);
            if (error) failures.push(error);
          }
      }
      expect(failures.join('\n')).toBe('');
    },
  );
});
