import { isReal, type Expr } from './ast.ts';
import { glslFloat } from './glsl.ts';
import { wgslFloat } from './wgsl.ts';
import { logPower, type NormalForm } from './normalForm.ts';
import type { GeneratedChunk } from './stepCode.ts';
import { splitDouble } from '../../../precision/df64/scene.ts';

/**
 * A formula step in df64 (float-float) arithmetic as straight-line operations on the functions of
 * `complex/df64` (and `complex/df64Div`): the one lowering that both the GLSL text (`formulaDf64Chunk`) and
 * its CPU mirror (`df64Mirror.ts`) read, so the two run the same operations in the same order. Real-valued
 * nodes are df64 scalars (vec2: hi, lo) and complex ones complex df64 (vec4: re.hi, re.lo, im.hi, im.lo).
 * A power is squared and multiplied in the order of `cdfPowi`, so z^p + c runs exactly as the built-in df64
 * loop does.
 */
export type Df64Op =
  /** a constant, split into float32 hi/lo parts where it is used */
  | { readonly op: 'const'; readonly re: number; readonly im: number }
  /** operands of one kind: df64Add / cdfAdd, df64Mul / cdfMul, df64Div / cdfDiv */
  | { readonly op: 'add' | 'mul' | 'div'; readonly a: number; readonly b: number }
  /** real a + complex b */
  | { readonly op: 'addReal'; readonly a: number; readonly b: number }
  /** real a + i × real b, exactly */
  | { readonly op: 'parts'; readonly a: number; readonly b: number }
  /** real a × complex b */
  | { readonly op: 'scale'; readonly a: number; readonly b: number }
  /** complex a / real b */
  | { readonly op: 'divReal'; readonly a: number; readonly b: number }
  /**
   * `complex`: real a as a complex; `imaginary`: real a × i; `timesI`: complex a × i (exact, where a df64
   * product by the constant i would cost two: the Burning Ship family writes its imaginary parts so)
   */
  | {
      readonly op: 'sqr' | 'neg' | 're' | 'im' | 'abs' | 'conj' | 'complex' | 'imaginary' | 'timesI';
      readonly a: number;
    };

/** One operation and the kind of its value. */
export interface Df64Instruction {
  readonly real: boolean;
  readonly op: Df64Op;
}

/** A step as operations; value 0 is z and value 1 is c (both complex), value k + 2 is instruction k's. */
export interface Df64Code {
  readonly code: readonly Df64Instruction[];
  /** the complex value the step returns */
  readonly result: number;
  /** whether `complex/df64Div` is called */
  readonly divides: boolean;
}

export function df64Code(expr: Expr): Df64Code {
  const code: Df64Instruction[] = [];
  const memo = new Map<string, number>();
  const real = [false, false];
  let divides = false;
  const push = (op: Df64Op, isRealValue: boolean): number => {
    // common subexpressions are computed once
    const key = JSON.stringify(op);
    const seen = memo.get(key);
    if (seen !== undefined) return seen;
    code.push({ real: isRealValue, op });
    real.push(isRealValue);
    const value = code.length + 1;
    memo.set(key, value);
    return value;
  };
  const imaginaryOf = (v: number): number | undefined => {
    const op = code[v - 2]?.op;
    return op?.op === 'imaginary' ? op.a : undefined;
  };
  const add = (a: number, b: number): number => {
    if (real[a] === real[b]) return push({ op: 'add', a, b }, real[a]!);
    const [x, y] = real[a] ? [a, b] : [b, a];
    const im = imaginaryOf(y);
    if (im !== undefined) return push({ op: 'parts', a: x, b: im }, false);
    return push({ op: 'addReal', a: x, b: y }, false);
  };
  const isI = (v: number): boolean => {
    const op = code[v - 2]?.op;
    return op?.op === 'const' && op.re === 0 && op.im === 1;
  };
  const mul = (a: number, b: number): number => {
    if (isI(a) || isI(b)) {
      const x = isI(a) ? b : a;
      return push({ op: real[x] ? 'imaginary' : 'timesI', a: x }, false);
    }
    if (real[a] === real[b]) return push({ op: 'mul', a, b }, real[a]!);
    return real[a] ? push({ op: 'scale', a, b }, false) : push({ op: 'scale', a: b, b: a }, false);
  };
  const emit = (e: Expr): number => {
    switch (e.op) {
      case 'z':
        return 0;
      case 'c':
        return 1;
      case 'const':
        return push({ op: 'const', re: e.re, im: e.im }, e.im === 0);
      case 'add':
        return add(emit(e.a), emit(e.b));
      case 'sub': {
        const a = emit(e.a);
        return add(a, push({ op: 'neg', a: emit(e.b) }, isReal(e.b)));
      }
      case 'mul':
        return mul(emit(e.a), emit(e.b));
      case 'div': {
        divides = true;
        const a = emit(e.a);
        const b = emit(e.b);
        if (isReal(e.b)) return push({ op: isReal(e.a) ? 'div' : 'divReal', a, b }, isReal(e.a));
        const numerator = isReal(e.a) ? push({ op: 'complex', a }, false) : a;
        return push({ op: 'div', a: numerator, b }, false);
      }
      case 'neg':
        return push({ op: 'neg', a: emit(e.a) }, isReal(e.a));
      case 're': {
        const a = emit(e.a);
        return real[a] ? a : push({ op: 're', a }, true);
      }
      case 'im': {
        const a = emit(e.a);
        return real[a] ? push({ op: 'const', re: 0, im: 0 }, true) : push({ op: 'im', a }, true);
      }
      case 'abs':
        return push({ op: 'abs', a: emit(e.a) }, true);
      case 'conj': {
        const a = emit(e.a);
        return real[a] ? a : push({ op: 'conj', a }, false);
      }
      case 'pow': {
        // square-and-multiply in the order of cdfPowi: squares of the base from the lowest bit up, multiplied
        // into the result as their bits are set (the first one taken as it is)
        let b = emit(e.a);
        let r: number | undefined;
        for (let k = e.n; k > 0; k >>= 1) {
          if (k & 1) r = r === undefined ? b : mul(r, b);
          if (k > 1) b = push({ op: 'sqr', a: b }, real[b]!);
        }
        return r!;
      }
    }
  };
  const value = emit(expr);
  const result = real[value] ? push({ op: 'complex', a: value }, false) : value;
  return { code, result, divides };
}

/** How one shading language spells what the df64 lowering writes. */
interface Df64Syntax {
  readonly vec2: string;
  readonly vec4: string;
  readonly int: string;
  readonly float: (x: number) => string;
  /** `cond ? yes : no`, both sides evaluated (their values are plain arithmetic) */
  readonly select: (cond: string, yes: string, no: string) => string;
  readonly declare: (type: string, name: string, value: string) => string;
  /** a uniform by name */
  readonly uniform: (name: string) => string;
  /** the step function's head, `name(z, c)` returning a complex df64, with `extra` parameters after c */
  readonly head: (name: string, extra: string) => string;
}

const GLSL_DF64: Df64Syntax = {
  vec2: 'vec2',
  vec4: 'vec4',
  int: 'int',
  float: glslFloat,
  select: (cond, yes, no) => `${cond} ? ${yes} : ${no}`,
  declare: (type, name, value) => `  ${type} ${name} = ${value};`,
  uniform: (name) => name,
  head: (name, extra) => `vec4 ${name}(vec4 z, vec4 c${extra ? `, int ${extra}` : ''}) {`,
};

const WGSL_DF64: Df64Syntax = {
  vec2: 'vec2f',
  vec4: 'vec4f',
  int: 'i32',
  float: wgslFloat,
  select: (cond, yes, no) => `select(${no}, ${yes}, ${cond})`,
  declare: (type, name, value) => `  let ${name}: ${type} = ${value};`,
  uniform: (name) => `u.${name}`,
  head: (name, extra) => `fn ${name}(z: vec4f, c: vec4f${extra ? `, ${extra}: i32` : ''}) -> vec4f {`,
};

/** A df64 literal: a double as its float32 hi and lo parts. */
function df64Literal(x: number, syntax: Df64Syntax): string {
  const [hi, lo] = splitDouble(x);
  return `${syntax.vec2}(${syntax.float(hi)}, ${syntax.float(lo)})`;
}

/** The expression of one operation, its operands written as `name` calls them. */
function expressionOf(ins: Df64Instruction, name: (value: number) => string, syntax: Df64Syntax): string {
  const { vec4 } = syntax;
  const op = ins.op;
  if (op.op === 'const') {
    // times d_one: a GPU compiler that sees a df64 operand's value may rewrite the error-free products
    // around it (as it may fold (a + b) − a into b), and products by a constant then lose their low parts
    const re = df64Literal(op.re, syntax);
    const one = syntax.uniform('d_one');
    return ins.real ? `${re} * ${one}` : `${vec4}(${re}, ${df64Literal(op.im, syntax)}) * ${one}`;
  }
  const a = name(op.a);
  switch (op.op) {
    case 'add':
      return ins.real ? `df64Add(${a}, ${name(op.b)})` : `cdfAdd(${a}, ${name(op.b)})`;
    case 'mul':
      return ins.real ? `df64Mul(${a}, ${name(op.b)})` : `cdfMul(${a}, ${name(op.b)})`;
    case 'div':
      return ins.real ? `df64Div(${a}, ${name(op.b)})` : `cdfDiv(${a}, ${name(op.b)})`;
    case 'addReal': {
      const b = name(op.b);
      return `${vec4}(df64Add(${a}, ${b}.xy), ${b}.zw)`;
    }
    case 'parts':
      return `${vec4}(${a}, ${name(op.b)})`;
    case 'scale': {
      const b = name(op.b);
      return `${vec4}(df64Mul(${a}, ${b}.xy), df64Mul(${a}, ${b}.zw))`;
    }
    case 'divReal': {
      const b = name(op.b);
      return `${vec4}(df64Div(${a}.xy, ${b}), df64Div(${a}.zw, ${b}))`;
    }
    case 'sqr':
      return ins.real ? `df64Sqr(${a})` : `cdfSqr(${a})`;
    case 'neg':
      return `-${a}`;
    case 're':
      return `${a}.xy`;
    case 'im':
      return `${a}.zw`;
    // a normalized df64 has the sign of its high part
    case 'abs':
      return syntax.select(`${a}.x < 0.0`, `-${a}`, a);
    case 'conj':
      return `${vec4}(${a}.xy, -${a}.zw)`;
    case 'complex':
      return `${vec4}(${a}, 0.0, 0.0)`;
    case 'imaginary':
      return `${vec4}(0.0, 0.0, ${a})`;
    case 'timesI':
      return `${vec4}(-${a}.zw, ${a}.xy)`;
  }
}

/** The function `name(z, c)` of one step. */
function stepFunction(step: Df64Code, name: string, syntax: Df64Syntax): string[] {
  const valueName = (v: number) => (v === 0 ? 'z' : v === 1 ? 'c' : `t${v - 2}`);
  const lines = [syntax.head(name, '')];
  // values the result depends on: an operand folded into another operation (the constant i) is left out
  const used = new Set([step.result]);
  for (let k = step.code.length - 1; k >= 0; k--) {
    const op = step.code[k]!.op;
    if (!used.has(k + 2) || op.op === 'const') continue;
    used.add(op.a);
    if ('b' in op) used.add(op.b);
  }
  step.code.forEach((ins, k) => {
    if (!used.has(k + 2)) return;
    const type = ins.real ? syntax.vec2 : syntax.vec4;
    lines.push(syntax.declare(type, `t${k}`, expressionOf(ins, valueName, syntax)));
  });
  lines.push(`  return ${valueName(step.result)};`, '}');
  return lines;
}

/**
 * A hybrid's step by the df64 escape loop's 1-based iteration number `n`: `formulaDf64Hybrid(z, c, n)`
 * over the steps' functions `formulaDf64Step0`….
 */
function hybridFunction(steps: number, syntax: Df64Syntax): string[] {
  const lines = [
    syntax.head('formulaDf64Hybrid', 'n'),
    syntax.declare(syntax.int, 'k', `(n - 1) % ${steps}`),
  ];
  for (let k = 0; k < steps - 1; k++) lines.push(`  if (k == ${k}) { return formulaDf64Step${k}(z, c); }`);
  lines.push(`  return formulaDf64Step${steps - 1}(z, c);`, '}');
  return lines;
}

/**
 * The GLSL `fractalDf64()` chunk of a normal form, the df64 twin of `formulaChunk`, around the shared df64
 * escape loop (`fractal/escapeDf64`): on the parameter plane z₀ = 0 and c the point; on the dynamical one z₀
 * the point (tested too) and c the uniform f_cDf. A hybrid picks its step by the loop's iteration number.
 */
export function formulaDf64Chunk(form: NormalForm, plane: 'parameter' | 'dynamical'): GeneratedChunk {
  const steps = form.formula.steps.map(df64Code);
  const out: string[] = [`// Generated in df64 from the normal form ${form.key}`];
  out.push('uniform int f_iterations;', 'uniform float f_bailout2;', 'uniform float f_logBailout;');
  if (plane === 'dynamical') out.push('uniform vec4 f_cDf;');
  steps.forEach((s, k) => out.push(...stepFunction(s, `formulaDf64Step${k}`, GLSL_DF64)));
  if (steps.length === 1) out.push('#define DF64_STEP(w) formulaDf64Step0(w, c)');
  else {
    out.push(...hybridFunction(steps.length, GLSL_DF64));
    // `n` is the df64 escape loop's 1-based iteration number
    out.push('#define DF64_STEP(w) formulaDf64Hybrid(w, c, n)');
  }
  out.push(`#define ESCAPE_LOG_POWER ${glslFloat(logPower(form))}`);
  if (plane === 'parameter') {
    out.push(
      'Channels fractalDf64(vec4 c) {',
      '  Channels ch = Channels(-1.0, 1.0, -1.0, 0.0);',
      '  vec4 z = vec4(0.0);',
      '#slot orbit_init',
    );
  } else {
    out.push(
      'Channels fractalDf64(vec4 point) {',
      '  Channels ch = Channels(-1.0, 1.0, -1.0, 0.0);',
      '  vec4 c = f_cDf;',
      '  vec4 z = point;',
      '  float r2 = z.x * z.x + z.z * z.z;',
      '#slot orbit_init',
      '#slot orbit_step',
      '  if (!(r2 <= f_bailout2)) {',
      '    ch.count = 0.0;',
      '    ch.cls = 0.0;',
      '    ch.nu = -log(0.5 * log(r2) / f_logBailout) / ESCAPE_LOG_POWER;',
      '    return ch;',
      '  }',
    );
  }
  out.push('#include <fractal/escapeDf64>', '  return ch;', '}');
  return { text: out.join('\n') + '\n', needs: needsOf(steps) };
}

/**
 * The WGSL `fractalDf64()` chunk of a normal form, the twin of `formulaDf64Chunk`: the same operations in
 * the same order, with `df64Step(z, c, n)` and `df64LogPower()` for the WGSL df64 escape loop.
 */
export function formulaDf64WgslChunk(form: NormalForm, plane: 'parameter' | 'dynamical'): GeneratedChunk {
  const steps = form.formula.steps.map(df64Code);
  const out: string[] = [`// Generated in df64 from the normal form ${form.key}`];
  out.push('#uniform f_iterations: i32;', '#uniform f_bailout2: f32;', '#uniform f_logBailout: f32;');
  if (plane === 'dynamical') out.push('#uniform f_cDf: vec4f;');
  steps.forEach((s, k) => out.push(...stepFunction(s, `formulaDf64Step${k}`, WGSL_DF64)));
  if (steps.length === 1)
    out.push('fn df64Step(w: vec4f, c: vec4f, n: i32) -> vec4f { return formulaDf64Step0(w, c); }');
  else {
    out.push(...hybridFunction(steps.length, WGSL_DF64));
    out.push('fn df64Step(w: vec4f, c: vec4f, n: i32) -> vec4f { return formulaDf64Hybrid(w, c, n); }');
  }
  out.push(`fn df64LogPower() -> f32 { return ${wgslFloat(logPower(form))}; }`);
  if (plane === 'parameter') {
    out.push(
      'fn fractalDf64(c: vec4f) -> Channels {',
      '  var ch = Channels(-1.0, 1.0, -1.0, 0.0);',
      '  var z = vec4f(0.0);',
      '#slot orbit_init',
    );
  } else {
    out.push(
      'fn fractalDf64(point: vec4f) -> Channels {',
      '  var ch = Channels(-1.0, 1.0, -1.0, 0.0);',
      '  let c = u.f_cDf;',
      '  var z = point;',
      '  let r2 = z.x * z.x + z.z * z.z;',
      '#slot orbit_init',
      '#slot orbit_step',
      '  if (!(r2 <= u.f_bailout2)) {',
      '    ch.count = 0.0;',
      '    ch.cls = 0.0;',
      '    ch.nu = -log(0.5 * log(r2) / u.f_logBailout) / df64LogPower();',
      '    return ch;',
      '  }',
    );
  }
  out.push('#include <fractal/escapeDf64>', '  return ch;', '}');
  return { text: out.join('\n') + '\n', needs: needsOf(steps) };
}

/** The chunks a df64 step calls into: the df64 functions, and the division where a step divides. */
function needsOf(steps: readonly Df64Code[]): string[] {
  return ['complex/df64', ...(steps.some((s) => s.divides) ? ['complex/df64Div'] : [])];
}
