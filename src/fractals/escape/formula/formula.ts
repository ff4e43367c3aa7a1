import { z } from '../../../schema/zod.ts';
import { complexNumber, fixedLimit, iterationLimit, num, oneOf } from '../../../schema/fields.ts';
import type {
  DeepSupport,
  EscapeChannels,
  EscapeFractalPlugin,
  FractalContext,
  GeneratedText,
  ShaderPart,
} from '../../../plugins/types.ts';
import { smoothCount } from '../complex.ts';
import { escapeUniforms } from '../escapeLoop.ts';
import { julia, juliaSchema } from '../julia.ts';
import { mandelbrot, mandelbrotSchema } from '../mandelbrot.ts';
import { notPerturbable } from '../../../precision/maps/mapExpr.ts';
import { orbitShaderSlots } from '../orbit.ts';
import { compileStep } from './evaluate.ts';
import { formulaChunk } from './glsl.ts';
import { formulaDf64Chunk, formulaDf64WgslChunk } from './df64.ts';
import { complexDf64Uniform } from '../../../precision/df64/scene.ts';
import { formulaWgslChunk } from './wgsl.ts';
import { logPower, normalForm, type NormalForm } from './normalForm.ts';
import { FormulaError, parseFormula } from './parse.ts';
import { FORMULA_PRESETS } from './presets.ts';

/** Normal forms by formula text: a scene re-parses its document on every frame. */
const forms = new Map<string, NormalForm>();
const FORMS_KEPT = 64;

/** The normal form of a formula's text; throws `FormulaError` naming the column. */
export function formulaForm(text: string): NormalForm {
  const known = forms.get(text);
  if (known) return known;
  const form = normalForm(parseFormula(text));
  if (forms.size >= FORMS_KEPT) forms.delete(forms.keys().next().value!);
  forms.set(text, form);
  return form;
}

const formulaText = z.string({ error: 'expected a formula such as "z^2 + c"' }).superRefine((text, ctx) => {
  try {
    formulaForm(text);
  } catch (error) {
    if (!(error instanceof FormulaError)) throw error;
    ctx.addIssue({ code: 'custom', message: error.message });
  }
});

export const formulaSchema = z.strictObject({
  type: z.literal('formula'),
  /** One step, or a hybrid's steps separated by ";"; the grammar and its limits are in `parse.ts`. */
  formula: formulaText.default('z^2 + c'),
  /** parameter: z₀ = 0 and c the point (Mandelbrot-style); dynamical: z₀ the point and c fixed (Julia-style) */
  plane: oneOf(['parameter', 'dynamical']).default('parameter'),
  /** the fixed c of the dynamical plane */
  c: complexNumber.default([-0.8, 0.156]),
  iterations: iterationLimit(10_000_000),
  bailout: num(1, 1e18, { exclusiveMin: true }).default(2),
  /** Stop when the orbit repeats exactly (one-step formulas; a hybrid's phase would make a repeat ambiguous). */
  periodicity: z.boolean().default(true),
});
export type FormulaParams = z.output<typeof formulaSchema>;

/** The largest power the built-in power-map loop takes (its `power` field's range). */
const BUILT_IN_POWERS = 32;

/** What a backend-complete escape fractal provides, at fixed parameters. */
interface Backends {
  shader(ctx: FractalContext): ShaderPart;
  reference(ctx: FractalContext): (x: number, y: number) => EscapeChannels;
  deep(): DeepSupport | string | undefined;
}

/**
 * The built-in fractal at these parameters, when the normal form is the power map z^p + c it iterates: then
 * every backend (float32, df64, perturbation) is the built-in's own, so the two give identical pixels.
 */
function builtIn(p: FormulaParams, form: NormalForm): Backends | undefined {
  if (form.power < 2 || form.power > BUILT_IN_POWERS) return undefined;
  const common = {
    power: form.power,
    iterations: p.iterations,
    bailout: p.bailout,
    periodicity: p.periodicity,
  };
  if (p.plane === 'parameter') {
    const params = mandelbrotSchema.parse({ type: 'mandelbrot', ...common });
    return {
      shader: (ctx) => mandelbrot.shader(params, ctx),
      reference: (ctx) => mandelbrot.reference(params, ctx),
      deep: () => mandelbrot.deep?.(params),
    };
  }
  const params = juliaSchema.parse({ type: 'julia', ...common, c: p.c });
  return {
    shader: (ctx) => julia.shader(params, ctx),
    reference: (ctx) => julia.reference(params, ctx),
    deep: () => julia.deep?.(params),
  };
}

/** A normal form's generated chunk in each language, and the chunks they call into (the same for both). */
interface FormulaChunks {
  readonly texts: GeneratedText;
  readonly needs: readonly string[];
}

/** Generated chunks by plane and normal form: one text per map and language, however its formula is spelled. */
const chunks = new Map<string, FormulaChunks>();

/** The generated program part of a normal form (chunk texts carried in the part, keyed by the normal form). */
function generatedPart(p: FormulaParams, form: NormalForm, ctx: FractalContext): ShaderPart {
  const cacheKey = `${p.plane}|${form.key}`;
  let chunk = chunks.get(cacheKey);
  if (!chunk) {
    const glsl = formulaChunk(form, p.plane);
    const wgsl = formulaWgslChunk(form, p.plane);
    chunk = {
      texts: { glsl: glsl.text, wgsl: wgsl.text },
      needs: [...new Set([...glsl.needs, ...wgsl.needs])],
    };
    if (chunks.size >= FORMS_KEPT) chunks.delete(chunks.keys().next().value!);
    chunks.set(cacheKey, chunk);
  }
  const single = form.formula.steps.length === 1;
  return {
    chunks: [...chunk.needs, 'fractal/formula'],
    generatedChunks: { 'fractal/formula': chunk.texts },
    defines: {
      F_PERIODICITY: p.periodicity && single,
      // Four steps per loop pass, unless an orbit trap needs every step's value or a hybrid the step number.
      F_UNROLL: single && !ctx.needs.includes('trap'),
    },
    slots: orbitShaderSlots(ctx.needs),
    uniforms: { ...escapeUniforms(p), ...(p.plane === 'dynamical' ? { f_c: p.c } : {}) },
  };
}

/** Generated df64 chunks by plane and normal form, as `chunks`. */
const df64Chunks = new Map<string, FormulaChunks>();

/** The generated df64 program part of a normal form: the float32 part's channels, in df64 arithmetic. */
function generatedDf64Part(p: FormulaParams, form: NormalForm, ctx: FractalContext): ShaderPart {
  const cacheKey = `${p.plane}|${form.key}`;
  let chunk = df64Chunks.get(cacheKey);
  if (!chunk) {
    const glsl = formulaDf64Chunk(form, p.plane);
    const wgsl = formulaDf64WgslChunk(form, p.plane);
    chunk = {
      texts: { glsl: glsl.text, wgsl: wgsl.text },
      needs: [...new Set([...glsl.needs, ...wgsl.needs])],
    };
    if (df64Chunks.size >= FORMS_KEPT) df64Chunks.delete(df64Chunks.keys().next().value!);
    df64Chunks.set(cacheKey, chunk);
  }
  return {
    chunks: [...chunk.needs, 'fractal/formulaDf64'],
    generatedChunks: { 'fractal/formulaDf64': chunk.texts },
    defines: { F_PERIODICITY: p.periodicity && form.formula.steps.length === 1 },
    slots: orbitShaderSlots(ctx.needs),
    uniforms: {
      d_one: 1,
      ...escapeUniforms(p),
      ...(p.plane === 'dynamical' ? { f_cDf: complexDf64Uniform(p.c[0], p.c[1]) } : {}),
    },
  };
}

/**
 * The CPU reference of the generated program, in double precision, step by step in the same order. An exact
 * repeat of the orbit (one-step formulas) proves the point bounded: no higher limit changes its count.
 */
function generatedReference(p: FormulaParams, form: NormalForm, trap: boolean) {
  const steps = form.formula.steps.map(compileStep);
  const period = steps.length;
  const bailout2 = p.bailout * p.bailout;
  const exponent = Math.exp(logPower(form));
  const periodicity = p.periodicity && period === 1;
  const iterations = fixedLimit(p.iterations);
  const out = new Float64Array(2);
  return (px: number, py: number): EscapeChannels => {
    const dynamical = p.plane === 'dynamical';
    const cx = dynamical ? p.c[0] : px;
    const cy = dynamical ? p.c[1] : py;
    let x = dynamical ? px : 0;
    let y = dynamical ? py : 0;
    let minTrap = Infinity;
    if (dynamical) {
      const r2 = x * x + y * y;
      minTrap = Math.sqrt(r2);
      if (r2 > bailout2)
        return { count: 0, cls: 0, nu: smoothCount(0, x, y, p.bailout, exponent), trap: trap ? minTrap : 0 };
    }
    let savedX = x;
    let savedY = y;
    let since = 0;
    let window = 8;
    for (let n = 1; n <= iterations; n++) {
      steps[(n - 1) % period]!(x, y, cx, cy, out);
      x = out[0]!;
      y = out[1]!;
      const r2 = x * x + y * y;
      if (trap) minTrap = Math.min(minTrap, Math.sqrt(r2));
      if (r2 > bailout2)
        return { count: n, cls: 0, nu: smoothCount(n, x, y, p.bailout, exponent), trap: trap ? minTrap : 0 };
      if (periodicity) {
        if (x === savedX && y === savedY)
          return { count: -1, cls: 1, nu: -1, trap: trap ? minTrap : 0, proven: true };
        if (++since === window) {
          savedX = x;
          savedY = y;
          since = 0;
          window *= 2;
        }
      }
    }
    return { count: -1, cls: 1, nu: -1, trap: trap ? minTrap : 0 };
  };
}

export const formula: EscapeFractalPlugin<typeof formulaSchema> = {
  id: 'formula',
  kind: 'escape',
  label: 'Formula',
  description:
    'Your own map in z, c, i, + − * /, ^n, re(), im(), abs() of a real and conj(); several separated by ";" are applied in turn.',
  schema: formulaSchema,
  interpolation: {
    formula: 'step',
    plane: 'step',
    c: 'linear',
    iterations: 'step',
    bailout: 'log',
    periodicity: 'step',
  },
  methods: ['complexPlot'],
  defaultColoring: 'smooth',
  presets: Object.fromEntries(
    Object.entries(FORMULA_PRESETS).map(([name, text]) => [name, { formula: text }]),
  ),
  iterations: (p) => p.iterations,
  autoDefault: { since: 4, formerly: 1000 },
  withLimit: (p, iterations) => ({ ...p, iterations }),
  shader: (p, ctx) => {
    const form = formulaForm(p.formula);
    const known = builtIn(p, form);
    return known ? known.shader(ctx) : generatedPart(p, form, ctx);
  },
  deep: (p) => {
    const form = formulaForm(p.formula);
    const support = builtIn(p, form)?.deep();
    if (support !== undefined) return support;
    const why =
      p.plane === 'dynamical'
        ? 'perturbation of a formula takes the parameter plane'
        : notPerturbable(form.formula.steps);
    const df64 = (ctx: FractalContext) => generatedDf64Part(p, form, ctx);
    if (why) return { map: `this formula cannot be perturbed: ${why}`, df64 };
    return {
      map: {
        plane: 'parameter',
        power: Math.exp(logPower(form)),
        iterations: fixedLimit(p.iterations),
        bailout: p.bailout,
        steps: form.formula.steps,
      },
      df64,
    };
  },
  reference: (p, ctx) => {
    const form = formulaForm(p.formula);
    const known = builtIn(p, form);
    if (known) return known.reference(ctx);
    return generatedReference(p, form, ctx.needs.includes('trap'));
  },
};
