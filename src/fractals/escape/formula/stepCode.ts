import type { Expr } from './ast.ts';

/**
 * One formula step as shading-language lines, node by node: every identifier and literal in the output is
 * one this generator writes (z, c, numbered temporaries, numbers the syntax formats itself), so no text of
 * the formula can reach a program. Real-valued nodes are scalars and complex ones two-vectors; common
 * subexpressions are computed once. GLSL and WGSL differ only in the words of `ShadingSyntax`, so the two
 * programs of one formula compute the same operations in the same order.
 */
export interface ShadingSyntax {
  /** the scalar and two-vector types */
  readonly real: string;
  readonly complex: string;
  /** a literal of a finite number */
  float(x: number): string;
  /** the declaration of temporary `name`, of type `type`, as one indented line */
  declare(type: string, name: string, value: string): string;
  /**
   * Literals go through temporaries too: WGSL evaluates an expression of literals alone when the module is
   * created, and one that overflows float32 (a fold the normal form leaves undone) fails the module there.
   */
  readonly bindLiterals: boolean;
}

export interface StepCode {
  readonly lines: readonly string[];
  readonly result: string;
  /** whether cdiv (complex/math) is called */
  readonly divides: boolean;
}

/** A generated chunk's text and what it calls into. */
export interface GeneratedChunk {
  readonly text: string;
  /** other chunks the text calls into */
  readonly needs: readonly string[];
}

/**
 * What a temporary holds: a real scalar, an imaginary one (b for b·i, as `i*abs(im(z))` in the Burning Ship
 * gives: no multiply by the zero real part, no add of it), or a two-vector. Only the kinds change the code:
 * a product or sum with an exact zero part is that zero, so the results are the same numbers.
 */
type Kind = 'real' | 'imag' | 'complex';

interface Value {
  readonly name: string;
  readonly kind: Kind;
  /** the imaginary unit itself, which a product turns by a quarter instead of multiplying */
  readonly unit?: boolean;
}

export function stepCode(expr: Expr, syntax: ShadingSyntax): StepCode {
  const { real: float, complex: vec2 } = syntax;
  const zero = syntax.float(0);
  const lines: string[] = [];
  const memo = new Map<string, string>();
  let divides = false;
  const bind = (value: string, kind: Kind): Value => {
    const seen = memo.get(value);
    if (seen !== undefined) return { name: seen, kind };
    const name = `t${memo.size}`;
    lines.push(syntax.declare(kind === 'complex' ? vec2 : float, name, value));
    memo.set(value, name);
    return { name, kind };
  };
  const literal = (text: string, kind: Kind): Value =>
    syntax.bindLiterals ? bind(text, kind) : { name: text, kind };
  /** The value as a two-vector expression (an imaginary or real one padded with its zero part). */
  const full = (v: Value): string =>
    v.kind === 'complex'
      ? v.name
      : v.kind === 'real'
        ? `${vec2}(${v.name}, ${zero})`
        : `${vec2}(${zero}, ${v.name})`;
  const re = (v: Value): string => (v.kind === 'imag' ? zero : v.kind === 'real' ? v.name : `${v.name}.x`);
  const im = (v: Value): string => (v.kind === 'real' ? zero : v.kind === 'imag' ? v.name : `${v.name}.y`);
  const sum = (a: Value, b: Value, s: '+' | '-'): Value => {
    const minus = s === '+' ? '' : '-';
    if (a.kind === b.kind) return bind(`${a.name} ${s} ${b.name}`, a.kind);
    // one part of the sum has a single term: it is taken as it is (negated for a subtracted one)
    const part = (x: Value, y: Value, of: (v: Value) => string) =>
      of(x) === zero ? `${minus}${of(y)}` : of(y) === zero ? of(x) : `${of(x)} ${s} ${of(y)}`;
    return bind(`${vec2}(${part(a, b, re)}, ${part(a, b, im)})`, 'complex');
  };
  const product = (a: Value, b: Value): Value => {
    if (a.unit || b.unit) {
      const [u, v] = a.unit ? [a, b] : [b, a];
      if (v.unit) return bind(`-${u.name}`, 'real');
      // i·x is x·i, i·(b·i) is −b, i·(x + yi) is −y + x·i
      if (v.kind === 'real') return { name: v.name, kind: 'imag' };
      if (v.kind === 'imag') return bind(`-${v.name}`, 'real');
      return bind(`${vec2}(-${v.name}.y, ${v.name}.x)`, 'complex');
    }
    if (a.kind === 'complex' && b.kind === 'complex')
      return bind(
        `${vec2}(${a.name}.x * ${b.name}.x - ${a.name}.y * ${b.name}.y, ${a.name}.x * ${b.name}.y + ${a.name}.y * ${b.name}.x)`,
        'complex',
      );
    if (a.kind === 'complex' || b.kind === 'complex') {
      const [v, k] = a.kind === 'complex' ? [a, b] : [b, a];
      // a two-vector times a real scales it; times b·i it turns: (x + yi)·bi = −yb + xb·i
      return k.kind === 'real'
        ? bind(`${v.name} * ${k.name}`, 'complex')
        : bind(`${vec2}(-(${v.name}.y * ${k.name}), ${v.name}.x * ${k.name})`, 'complex');
    }
    if (a.kind === 'imag' && b.kind === 'imag') return bind(`-(${a.name} * ${b.name})`, 'real');
    return bind(`${a.name} * ${b.name}`, a.kind === 'real' && b.kind === 'real' ? 'real' : 'imag');
  };
  const square = (b: Value): Value =>
    b.kind === 'complex'
      ? bind(
          `${vec2}(${b.name}.x * ${b.name}.x - ${b.name}.y * ${b.name}.y, ${syntax.float(2)} * ${b.name}.x * ${b.name}.y)`,
          'complex',
        )
      : product(b, b);
  // square-and-multiply in the order of `powi` (evaluate.ts)
  const power = (base: Value, n: number): Value => {
    let b = base;
    let r: Value | undefined;
    for (let k = n; k > 0; k >>= 1) {
      if (k & 1) r = r === undefined ? b : product(r, b);
      if (k > 1) b = square(b);
    }
    return r!;
  };
  const emit = (e: Expr): Value => {
    switch (e.op) {
      case 'z':
      case 'c':
        return { name: e.op, kind: 'complex' };
      case 'const':
        if (e.im === 0) return literal(syntax.float(e.re), 'real');
        // the unit is never written out alone: a product turns by it, a sum takes it with a variable
        if (e.re === 0 && e.im === 1) return { name: syntax.float(1), kind: 'imag', unit: true };
        if (e.re === 0) return literal(syntax.float(e.im), 'imag');
        return literal(`${vec2}(${syntax.float(e.re)}, ${syntax.float(e.im)})`, 'complex');
      case 'add':
      case 'sub':
        return sum(emit(e.a), emit(e.b), e.op === 'add' ? '+' : '-');
      case 'mul':
        return product(emit(e.a), emit(e.b));
      case 'div': {
        const a = emit(e.a);
        const b = emit(e.b);
        if (b.kind === 'real') return bind(`${a.name} / ${b.name}`, a.kind);
        divides = true;
        return bind(`cdiv(${full(a)}, ${full(b)})`, 'complex');
      }
      case 'neg': {
        const a = emit(e.a);
        return bind(`-${a.name}`, a.kind);
      }
      case 're': {
        const a = emit(e.a);
        return a.kind === 'real'
          ? a
          : a.kind === 'imag'
            ? literal(zero, 'real')
            : bind(`${a.name}.x`, 'real');
      }
      case 'im': {
        const a = emit(e.a);
        return a.kind === 'imag'
          ? { name: a.name, kind: 'real' }
          : a.kind === 'real'
            ? literal(zero, 'real')
            : bind(`${a.name}.y`, 'real');
      }
      case 'abs':
        return bind(`abs(${emit(e.a).name})`, 'real');
      case 'conj': {
        const a = emit(e.a);
        return a.kind === 'real'
          ? a
          : a.kind === 'imag'
            ? bind(`-${a.name}`, 'imag')
            : bind(`${vec2}(${a.name}.x, -${a.name}.y)`, 'complex');
      }
      case 'pow':
        return power(emit(e.a), e.n);
    }
  };
  const result = emit(expr);
  return { lines, result: full(result), divides };
}
