import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { formulaForm } from '../../../src/fractals/escape/formula/formula.ts';
import { formulaDf64Chunk, formulaDf64WgslChunk } from '../../../src/fractals/escape/formula/df64.ts';
import { formulaChunk } from '../../../src/fractals/escape/formula/glsl.ts';
import { FormulaError } from '../../../src/fractals/escape/formula/parse.ts';
import { formulaWgslChunk } from '../../../src/fractals/escape/formula/wgsl.ts';
import { nagaAvailable, nagaErrors } from '../../shaders/nagaGlsl.ts';
import { nagaWgslAvailable, tintAvailable, wgslErrors } from '../../shaders/nagaWgsl.ts';
import { programOf, wgslProgramOf } from '../../shaders/scenePrograms.ts';

/**
 * Hostile and random text against the formula parser: every string is either refused with a FormulaError
 * naming a column inside it, or becomes a program made only of the generator's own words.
 */

const HOSTILE = [
  '; } void main() { discard; }',
  '#define z 1',
  '*/ uniform float x; /*',
  '\n#version 300 es\n',
  'gl_FragColor = vec4(1.0);',
  'fn main() -> @location(0) vec4<f32> {',
  'z.x',
  'z[0]',
  'texture(f, z)',
  'abs(z)',
  'z^999999999999',
  'z^-1',
  '1e308*1e308',
  '0x10',
  'NaN',
  'Infinity',
  '\u0000',
  '\u202e',
  '😀',
  '\\',
  '`${z}`',
];
const PIECES = [
  'z',
  'c',
  'i',
  're(',
  'im(',
  'abs(',
  'conj(',
  '(',
  ')',
  '+',
  '-',
  '*',
  '/',
  '^',
  '2',
  '3',
  '0.5',
  ';',
  ' ',
  '1e30',
  '.',
  'e',
];

/** Words a generated chunk may contain: GLSL and WGSL keywords and built-ins it uses, and its own names. */
const ALLOWED_WORDS = new Set([
  'uniform',
  'int',
  'float',
  'vec2',
  'return',
  'if',
  'define',
  'include',
  'slot',
  'Channels',
  'fractal',
  'ch',
  'z',
  'c',
  'w',
  'k',
  'n',
  'x',
  'y',
  'point',
  'abs',
  'cdiv',
  'dot',
  'log',
  'f_iterations',
  'f_bailout2',
  'f_logBailout',
  'f_c',
  'r2',
  'count',
  'cls',
  'nu',
  'orbit_init',
  'orbit_step',
  'ESCAPE_STEP',
  'ESCAPE_LOG_POWER',
  'formulaHybrid',
  'escapeLoop',
  'Generated',
  'from',
  'the',
  'normal',
  'form',
  'i',
  're',
  'im',
  'conj',
  'e',
  // WGSL
  'fn',
  'let',
  'var',
  'f32',
  'i32',
  'vec2f',
  'u',
  'escapeStep',
  'escapeLogPower',
  // df64
  'vec4',
  'xy',
  'zw',
  'in',
  'df64',
  'df64Add',
  'df64Mul',
  'df64Sqr',
  'df64Div',
  'cdfAdd',
  'cdfMul',
  'cdfSqr',
  'cdfDiv',
  'f_cDf',
  'd_one',
  'fractalDf64',
  'escapeDf64',
  'DF64_STEP',
  'formulaDf64Hybrid',
  // df64 in WGSL
  'vec4f',
  'select',
  'df64Step',
  'df64LogPower',
]);

/** Each generator, with the characters its language's chunk may hold (WGSL adds `:` of its declarations). */
const GENERATORS = [
  { generate: formulaChunk, alphabet: /^[A-Za-z0-9_ .,;()={}+\-*/%<>#^\n]*$/ },
  { generate: formulaWgslChunk, alphabet: /^[A-Za-z0-9_ .,;:()={}+\-*/%<>#^\n]*$/ },
  // df64 adds the conditional of abs() and the dynamical plane's test of z₀
  { generate: formulaDf64Chunk, alphabet: /^[A-Za-z0-9_ .,;:?!()={}+\-*/%<>#^\n]*$/ },
  { generate: formulaDf64WgslChunk, alphabet: /^[A-Za-z0-9_ .,;:!()={}+\-*/%<>#^\n]*$/ },
];

function check(text: string): 'refused' | 'accepted' {
  let form;
  try {
    form = formulaForm(text);
  } catch (error) {
    expect(error).toBeInstanceOf(FormulaError);
    const column = (error as FormulaError).column;
    expect(column).toBeGreaterThanOrEqual(1);
    expect(column).toBeLessThanOrEqual(Math.min(text.length, 1000) + 1);
    expect((error as Error).message).toMatch(/ at column \d+$/);
    return 'refused';
  }
  for (const plane of ['parameter', 'dynamical'] as const)
    for (const { generate, alphabet } of GENERATORS) {
      const { text: chunk } = generate(form, plane);
      for (const word of chunk.match(/[A-Za-z_][A-Za-z_0-9]*/g) ?? []) {
        if (/^(t|formulaStep|formulaDf64Step)\d+$/.test(word) || ALLOWED_WORDS.has(word)) continue;
        throw new Error(`generated word ${JSON.stringify(word)} from ${JSON.stringify(text)}`);
      }
      // the generator's alphabet only: no quote, backslash, backtick, bracket or other character of the input
      expect(chunk).toMatch(alphabet);
      // every literal is one a float32 program can hold
      for (const literal of chunk.match(/\b\d[\d.]*(?:e[+-]?\d+)?/g) ?? [])
        expect(Math.abs(Number(literal))).toBeLessThan(1e38);
    }
  return 'accepted';
}

const hostileText = fc.oneof(
  fc.string({ maxLength: 80 }),
  fc.string({ unit: 'binary', maxLength: 40 }),
  fc.array(fc.constantFrom(...PIECES, ...HOSTILE), { maxLength: 40 }).map((parts) => parts.join('')),
  fc.constantFrom(...HOSTILE),
);

/** Formulas of the grammar, to be accepted (depth kept inside the limit). */
const grammarText: fc.Arbitrary<string> = fc.letrec<{ e: string }>((tie) => ({
  e: fc.oneof(
    { depthSize: 'small', withCrossShrink: true },
    fc.constantFrom('z', 'c', 'i', '2', '0.25', '1e-3'),
    fc.tuple(tie('e'), fc.constantFrom('+', '-', '*', '/'), tie('e')).map(([a, op, b]) => `${a} ${op} ${b}`),
    fc.tuple(tie('e'), fc.integer({ min: 1, max: 64 })).map(([a, n]) => `(${a})^${n}`),
    tie('e').map((a) => `conj(${a})`),
    tie('e').map((a) => `abs(re(${a}))`),
    tie('e').map((a) => `im(${a})`),
    tie('e').map((a) => `-(${a})`),
  ),
})).e;

describe('formula fuzzing', () => {
  it('refuses hostile text with a column, or generates only its own words', () => {
    let refused = 0;
    fc.assert(
      fc.property(hostileText, (text) => {
        if (check(text) === 'refused') refused++;
      }),
      { numRuns: 4000, seed: 17 },
    );
    expect(refused).toBeGreaterThan(3000);
  });

  it('accepts grammar formulas and generates from the tree alone', () => {
    let accepted = 0;
    fc.assert(
      fc.property(grammarText, (text) => {
        if (check(text) === 'accepted') accepted++;
      }),
      { numRuns: 2000, seed: 17 },
    );
    expect(accepted).toBeGreaterThan(1500);
  });

  it('stays fast and bounded on huge and deep input', () => {
    for (const text of [
      'z'.repeat(100_000),
      '('.repeat(100_000),
      `${'('.repeat(500)}z${')'.repeat(500)}`,
      '-'.repeat(999) + 'z',
      'z^64^64',
      Array.from({ length: 300 }, () => 'z').join('+'),
      'z*'.repeat(499) + 'z',
    ])
      expect(check(text)).toBe('refused');
    // the limits leave room for real formulas: the longest allowed power chain still compiles
    expect(check('((((z^64)^64)^64)^64)^64 + c')).toBe('accepted');
  });

  it.skipIf(!nagaAvailable)('a sample of random grammar formulas validates with naga', () => {
    const samples = fc.sample(grammarText, { numRuns: 40, seed: 7 });
    const failures: string[] = [];
    for (const [k, text] of samples.entries()) {
      if (check(text) !== 'accepted') continue;
      const error = nagaErrors(
        programOf({ fractal: { type: 'formula', formula: text } }, 'raw').source,
        `sample ${k}`,
      );
      if (error) failures.push(`${text}\n${error}`);
    }
    expect(failures.join('\n')).toBe('');
  });

  it.skipIf(!nagaAvailable)(
    'a sample of random grammar formulas, on both planes, gives df64 GLSL that naga validates',
    () => {
      const samples = fc.sample(grammarText, { numRuns: 60, seed: 11 });
      const failures: string[] = [];
      let validated = 0;
      for (const [k, text] of samples.entries()) {
        if (check(text) !== 'accepted') continue;
        const plane = k % 2 ? 'dynamical' : 'parameter';
        const render = { method: 'complexPlot', center: ['-0.2', '0.3'], scale: '1e-7', precision: 'df64' };
        const program = programOf({ fractal: { type: 'formula', formula: text, plane }, render }, 'raw');
        expect(program.chunks).toContain('fractal/formulaDf64');
        const error = nagaErrors(program.source, `df64 sample ${k}`);
        if (error) failures.push(`${text}\n${error}`);
        validated++;
      }
      expect(failures.join('\n')).toBe('');
      expect(validated).toBeGreaterThan(45);
    },
  );

  // The WGSL twin, through both validators: tint is the compiler the browser runs.
  for (const tool of ['naga', 'tint'] as const)
    it.skipIf(!(tool === 'naga' ? nagaWgslAvailable : tintAvailable))(
      `a sample of random grammar formulas, on both planes, gives WGSL that ${tool} validates`,
      () => {
        const samples = fc.sample(grammarText, { numRuns: 40, seed: 7 });
        const failures: string[] = [];
        let validated = 0;
        for (const [k, text] of samples.entries()) {
          if (check(text) !== 'accepted') continue;
          const plane = k % 2 ? 'dynamical' : 'parameter';
          const program = wgslProgramOf({ fractal: { type: 'formula', formula: text, plane } }, 'raw');
          const error = wgslErrors(program.source, `sample ${k}`, tool);
          if (error) failures.push(`${text}\n${error}`);
          validated++;
        }
        expect(failures.join('\n')).toBe('');
        expect(validated).toBeGreaterThan(30);
      },
    );
});
