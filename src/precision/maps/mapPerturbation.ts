import { ENTRY, type MapBla } from './mapBla.ts';
import type { MapExpr } from './mapExpr.ts';
import type { MapOrbit } from './mapOrbit.ts';

/**
 * Perturbation of a map given as opcodes, with double-precision deltas: each node carries its reference
 * value N (from the reference Z and C, in double) and its delta δN = N(Z + δ, C + δc) − N(Z, C), computed by
 * rules that never subtract two nearby large values:
 * - δ(a·b) = A·δb + δa·(B + δb), δ(a²) = δa·(2A + δa), powers by square-and-multiply of those;
 * - δ|x| by the sign cases of x and x + δx ("diffabs"): δx or −δx where the signs agree, ±(2X + δx) where
 *   the orbit crosses the fold, so the exact difference is kept across it;
 * - re, im, conj, sums and negation are linear.
 * The escape loop adds the reference: z_n = Z_m + δ_m, and rebases (Zhuoran's method) onto the start of the
 * reference when |z_n| < |δ_m| or the reference ends.
 */

type Op = 'add' | 'sub' | 'mul' | 'neg' | 're' | 'im' | 'abs' | 'conj' | 'sqr';

interface Instruction {
  readonly op: Op;
  readonly dst: number;
  readonly a: number;
  readonly b: number;
}

/** One step's delta: reads Z (ref z), δ, C, δc; writes δ' to out[0], out[1]. */
export type DeltaStep = (
  zx: number,
  zy: number,
  dx: number,
  dy: number,
  cx: number,
  cy: number,
  dcx: number,
  dcy: number,
  out: Float64Array,
) => void;

/** A step's instructions over registers (0 is z, 1 is c, then constants and nodes) and its result register. */
interface Program {
  readonly code: readonly Instruction[];
  readonly constants: readonly (readonly [number, number, number])[];
  readonly registers: number;
  readonly result: number;
}

function program(expr: MapExpr): Program {
  const code: Instruction[] = [];
  const constants: [number, number, number][] = [];
  let next = 2;
  const push = (op: Op, a: number, b = 0): number => {
    const dst = next++;
    code.push({ op, dst, a, b });
    return dst;
  };
  const emit = (e: MapExpr): number => {
    switch (e.op) {
      case 'z':
        return 0;
      case 'c':
        return 1;
      case 'const': {
        const reg = next++;
        constants.push([reg, e.re, e.im]);
        return reg;
      }
      case 'add':
      case 'sub':
      case 'mul':
        return push(e.op, emit(e.a), emit(e.b));
      case 'div':
        throw new Error('perturbation takes no division (see notPerturbable)');
      case 'pow': {
        let base = emit(e.a);
        let result: number | undefined;
        for (let k = e.n; k > 0; k >>= 1) {
          if (k & 1) result = result === undefined ? base : push('mul', result, base);
          if (k > 1) base = push('sqr', base);
        }
        return result!;
      }
      default:
        return push(e.op, emit(e.a));
    }
  };
  const result = emit(expr);
  return { code, constants, registers: next, result };
}

/**
 * One step's delta as a function of its own: straight-line code generated from the instructions, with
 * constants folded and the terms of exact zeros (a constant's delta, re/im/abs's imaginary part) dropped,
 * so a step costs what a hand-written one does. Where the page forbids generated code (a content security
 * policy without 'unsafe-eval'), the instructions are interpreted instead (`interpretDeltaStep`).
 */
export function compileDeltaStep(expr: MapExpr): DeltaStep {
  const p = program(expr);
  const body = bodyOf(p);
  if (body === undefined) return interpret(p);
  let step: DeltaStep;
  try {
    step = (new Function(stepSource(body)) as () => DeltaStep)();
  } catch (error) {
    if (error instanceof EvalError) return interpret(p);
    throw error;
  }
  bodies.set(step, body);
  return step;
}

/** The same step, interpreted: what a page that forbids generated code runs. */
export function interpretDeltaStep(expr: MapExpr): DeltaStep {
  return interpret(program(expr));
}

/**
 * The source `compileDeltaStep` makes a function of, or undefined where it interprets instead (a constant
 * folds to a number with no source form, beyond the double range).
 */
export function deltaStepSource(expr: MapExpr): string | undefined {
  const body = bodyOf(program(expr));
  return body && stepSource(body);
}

/**
 * A step as generated code: statements over the inputs zx, zy (the reference Z), dx, dy (δ), cx, cy (C),
 * dcx, dcy (δc), and the expressions of the new δ.
 */
interface StepBody {
  readonly lines: readonly string[];
  readonly p: string;
  readonly q: string;
}

/** Each generated step's body, for the point loops that inline it (`pointLoopOf`). */
const bodies = new WeakMap<DeltaStep, StepBody>();

const stepSource = (body: StepBody): string =>
  [
    'return function deltaStep(zx, zy, dx, dy, cx, cy, dcx, dcy, out) {',
    ...body.lines,
    `out[0] = ${body.p};`,
    `out[1] = ${body.q};`,
    '};',
  ].join('\n');

/**
 * What generated source may hold: names, numbers, operators and punctuation; no quote, backslash or
 * backtick, so no string of any kind.
 */
const SOURCE_ALPHABET = /^[A-Za-z0-9_\s.,;:=+\-*/%&|!()[\]{}<>?]*$/;

class NoSourceForm extends Error {}

function bodyOf(p: Program): StepBody | undefined {
  let body: StepBody;
  try {
    body = generate(p);
  } catch (error) {
    if (error instanceof NoSourceForm) return undefined;
    throw error;
  }
  // the templates hold nothing else: a guard against one that would
  return [...body.lines, body.p, body.q].every((line) => SOURCE_ALPHABET.test(line)) ? body : undefined;
}

/**
 * A part of a register in generated code: a number known when the code is made, or the name of a variable.
 * The source holds only these names (made here from register indices), numbers formatted here and the fixed
 * templates below: no text a user typed reaches it.
 */
type Part = number | string;

function generate(p: Program): StepBody {
  const lines: string[] = [];
  let temps = 0;
  const lit = (v: number): string => {
    if (!Number.isFinite(v)) throw new NoSourceForm();
    return Object.is(v, -0) ? '(-0)' : v < 0 ? `(${String(v)})` : String(v);
  };
  const text = (a: Part): string => (typeof a === 'number' ? lit(a) : a);
  // a compound expression becomes a variable, so every operand below is a name or a number
  const bind = (e: Part): Part => {
    if (typeof e === 'number' || /^[a-z]+[0-9]*$/.test(e)) return e;
    const name = `t${temps++}`;
    lines.push(`const ${name} = ${e};`);
    return name;
  };
  const mul = (a: Part, b: Part): Part => {
    if (typeof a === 'number' && typeof b === 'number') return a * b;
    if (a === 0 || b === 0) return 0;
    if (a === 1) return b;
    if (b === 1) return a;
    return `(${text(a)} * ${text(b)})`;
  };
  const add = (a: Part, b: Part): Part => {
    if (typeof a === 'number' && typeof b === 'number') return a + b;
    if (a === 0) return b;
    if (b === 0) return a;
    return `(${text(a)} + ${text(b)})`;
  };
  const neg = (a: Part): Part => (typeof a === 'number' ? -a : `(-${a})`);
  const sub = (a: Part, b: Part): Part => {
    if (typeof a === 'number' && typeof b === 'number') return a - b;
    if (b === 0) return a;
    if (a === 0) return neg(b);
    return `(${text(a)} - ${text(b)})`;
  };
  // per register: reference value (x, y) and delta (p, q)
  const regs: { x: Part; y: Part; p: Part; q: Part }[] = [
    { x: 'zx', y: 'zy', p: 'dx', q: 'dy' },
    { x: 'cx', y: 'cy', p: 'dcx', q: 'dcy' },
  ];
  for (const [reg, re, im] of p.constants) regs[reg] = { x: re, y: im, p: 0, q: 0 };
  for (const { op, dst, a, b } of p.code) {
    const A = regs[a]!;
    const B = regs[b]!;
    let x: Part;
    let y: Part;
    let dp: Part;
    let dq: Part;
    switch (op) {
      case 'add':
      case 'sub': {
        const f = op === 'add' ? add : sub;
        [x, y, dp, dq] = [f(A.x, B.x), f(A.y, B.y), f(A.p, B.p), f(A.q, B.q)];
        break;
      }
      case 'mul': {
        x = sub(mul(A.x, B.x), mul(A.y, B.y));
        y = add(mul(A.x, B.y), mul(A.y, B.x));
        // A·δb + δa·(B + δb)
        const sx = bind(add(B.x, B.p));
        const sy = bind(add(B.y, B.q));
        dp = add(sub(mul(A.x, B.p), mul(A.y, B.q)), sub(mul(A.p, sx), mul(A.q, sy)));
        dq = add(add(mul(A.x, B.q), mul(A.y, B.p)), add(mul(A.p, sy), mul(A.q, sx)));
        break;
      }
      case 'sqr': {
        x = sub(mul(A.x, A.x), mul(A.y, A.y));
        y = mul(mul(2, A.x), A.y);
        // δa·(2A + δa)
        const sx = bind(add(mul(2, A.x), A.p));
        const sy = bind(add(mul(2, A.y), A.q));
        dp = sub(mul(A.p, sx), mul(A.q, sy));
        dq = add(mul(A.p, sy), mul(A.q, sx));
        break;
      }
      case 'neg':
        [x, y, dp, dq] = [neg(A.x), neg(A.y), neg(A.p), neg(A.q)];
        break;
      case 're':
        [x, y, dp, dq] = [A.x, 0, A.p, 0];
        break;
      case 'im':
        [x, y, dp, dq] = [A.y, 0, A.q, 0];
        break;
      case 'conj':
        [x, y, dp, dq] = [A.x, neg(A.y), A.p, neg(A.q)];
        break;
      case 'abs': {
        x = typeof A.x === 'number' ? Math.abs(A.x) : `Math.abs(${A.x})`;
        y = 0;
        dq = 0;
        dp = A.p === 0 ? 0 : diffabsText(text(A.x), text(A.p));
        break;
      }
    }
    regs[dst] = { x: bind(x), y: bind(y), p: bind(dp), q: bind(dq) };
  }
  const out = regs[p.result]!;
  // only what the delta needs: reference values feed it only through products
  const needed = new Set([text(out.p), text(out.q)]);
  const kept: string[] = [];
  for (let k = lines.length - 1; k >= 0; k--) {
    const line = lines[k]!;
    if (!needed.has(line.slice(6, line.indexOf(' ', 6)))) continue;
    kept.unshift(line);
    for (const name of line.slice(line.indexOf('=')).match(/t[0-9]+/g) ?? []) needed.add(name);
  }
  return { lines: kept, p: text(out.p), q: text(out.q) };
}

/** diffabs as an expression over two names or numbers. */
const diffabsText = (X: string, d: string): string =>
  `(${X} >= 0 ? (${X} + ${d} >= 0 ? ${d} : -(2 * ${X} + ${d})) : (${X} + ${d} > 0 ? 2 * ${X} + ${d} : -${d}))`;

function interpret({ code, constants, registers: next, result }: Program): DeltaStep {
  // per register: reference value (X, Y) and delta (P, Q)
  const X = new Float64Array(next);
  const Y = new Float64Array(next);
  const P = new Float64Array(next);
  const Q = new Float64Array(next);
  for (const [reg, re, im] of constants) {
    X[reg] = re;
    Y[reg] = im;
  }
  return (zx, zy, dx, dy, cx, cy, dcx, dcy, out) => {
    X[0] = zx;
    Y[0] = zy;
    P[0] = dx;
    Q[0] = dy;
    X[1] = cx;
    Y[1] = cy;
    P[1] = dcx;
    Q[1] = dcy;
    for (const { op, dst, a, b } of code) {
      const ax = X[a]!;
      const ay = Y[a]!;
      const pa = P[a]!;
      const qa = Q[a]!;
      switch (op) {
        case 'add':
          X[dst] = ax + X[b]!;
          Y[dst] = ay + Y[b]!;
          P[dst] = pa + P[b]!;
          Q[dst] = qa + Q[b]!;
          break;
        case 'sub':
          X[dst] = ax - X[b]!;
          Y[dst] = ay - Y[b]!;
          P[dst] = pa - P[b]!;
          Q[dst] = qa - Q[b]!;
          break;
        case 'mul': {
          const bx = X[b]!;
          const by = Y[b]!;
          const pb = P[b]!;
          const qb = Q[b]!;
          X[dst] = ax * bx - ay * by;
          Y[dst] = ax * by + ay * bx;
          // A·δb + δa·(B + δb)
          const sx = bx + pb;
          const sy = by + qb;
          P[dst] = ax * pb - ay * qb + (pa * sx - qa * sy);
          Q[dst] = ax * qb + ay * pb + (pa * sy + qa * sx);
          break;
        }
        case 'sqr': {
          X[dst] = ax * ax - ay * ay;
          Y[dst] = 2 * ax * ay;
          // δa·(2A + δa)
          const sx = 2 * ax + pa;
          const sy = 2 * ay + qa;
          P[dst] = pa * sx - qa * sy;
          Q[dst] = pa * sy + qa * sx;
          break;
        }
        case 'neg':
          X[dst] = -ax;
          Y[dst] = -ay;
          P[dst] = -pa;
          Q[dst] = -qa;
          break;
        case 're':
          X[dst] = ax;
          Y[dst] = 0;
          P[dst] = pa;
          Q[dst] = 0;
          break;
        case 'im':
          X[dst] = ay;
          Y[dst] = 0;
          P[dst] = qa;
          Q[dst] = 0;
          break;
        case 'conj':
          X[dst] = ax;
          Y[dst] = -ay;
          P[dst] = pa;
          Q[dst] = -qa;
          break;
        case 'abs':
          X[dst] = Math.abs(ax);
          Y[dst] = 0;
          P[dst] = diffabs(ax, pa);
          Q[dst] = 0;
          break;
      }
    }
    out[0] = P[result]!;
    out[1] = Q[result]!;
  };
}

/** |X + d| − |X| without cancellation: the sign cases of X and X + d. */
export function diffabs(X: number, d: number): number {
  if (X >= 0) return X + d >= 0 ? d : -(2 * X + d);
  return X + d > 0 ? 2 * X + d : -d;
}

/** Where a perturbed orbit ended: its count (−1 bounded), last z and smallest |z|² (for the trap channel). */
export interface MapPointResult {
  count: number;
  zx: number;
  zy: number;
  minR2: number;
}

/**
 * A point's state where a raise of the limit continues it: [n, m, δx, δy, min |z|², phase], n the iteration
 * the loop goes on with; n = 0: none, the point ends alike at every higher limit. A point's path at a higher
 * limit is its path at this one up to the first step this limit decided (a skip refused by the limit, or near
 * the end of an orbit the limit cut, where a longer orbit's table and rebases differ), so the state is the
 * one before that step; a point at the limit with no such step continues from its state there.
 */
export const MAP_STATE = 6;

/** What a point loop continues from and keeps (`MAP_STATE` numbers each; null: from the start, nothing kept). */
export interface MapPointKeep {
  readonly from: Float64Array | null;
  readonly kept: Float64Array | null;
}

const NO_KEEP: MapPointKeep = { from: null, kept: null };

/** A generated point loop (`pointLoopOf`): perturbMapPoint's loop with the map's steps inline. */
type PointLoop = (
  X: Float64Array,
  Y: Float64Array,
  cx: number,
  cy: number,
  last: number,
  levels: readonly Float64Array[],
  reach: number,
  dcx: number,
  dcy: number,
  maxiter: number,
  limit: number,
  result: MapPointResult,
  from: Float64Array | null,
  kept: Float64Array | null,
) => number;

const loops = new WeakMap<readonly DeltaStep[], PointLoop | null>();

/**
 * perturbMapPoint's loop as one generated function with the steps' bodies inline, where every step was
 * generated (none interpreted or wrapped): the step costs no call and its reference loads stay in registers.
 * It is the loop below statement for statement (a test holds the two to the same counts, last z and trap).
 */
function pointLoopOf(steps: readonly DeltaStep[]): PointLoop | null {
  const known = loops.get(steps);
  if (known !== undefined) return known;
  const source = pointLoopSource(steps);
  let loop: PointLoop | null = null;
  if (source !== undefined)
    try {
      loop = (new Function(source) as () => PointLoop)();
    } catch (error) {
      if (!(error instanceof EvalError)) throw error;
    }
  loops.set(steps, loop);
  return loop;
}

/** The source of the point loop of these steps, or undefined where one of them was not generated. */
export function pointLoopSource(steps: readonly DeltaStep[]): string | undefined {
  const found = steps.map((step) => bodies.get(step));
  if (!found.every((b) => b !== undefined)) return undefined;
  const inline = (b: StepBody) => [...b.lines, `ex = ${b.p};`, `ey = ${b.q};`].join('\n');
  const apply =
    found.length === 1
      ? `{\n${inline(found[0]!)}\n}`
      : `switch (phase) {\n${found.map((b, k) => `case ${k}: {\n${inline(b)}\nbreak;\n}`).join('\n')}\n}`;
  const source = POINT_LOOP.replace('PERIOD', String(steps.length))
    .replace('ENTRY', String(ENTRY))
    .replace('STEP', apply);
  return SOURCE_ALPHABET.test(source) ? source : undefined;
}

/** The template of a point loop: STEP sets ex, ey from zx, zy (Z_m), dx, dy, cx, cy, dcx, dcy. */
const POINT_LOOP = `function save(kept, n, m, dx, dy, minR2, phase) {
kept[0] = n;
kept[1] = m;
kept[2] = dx;
kept[3] = dy;
kept[4] = minR2;
kept[5] = phase;
}
return function pointLoop(X, Y, cx, cy, last, levels, reach, dcx, dcy, maxiter, limit, result, from, kept) {
const period = PERIOD;
const top0 = levels.length - 1;
const dcNorm = Math.abs(dcx) + Math.abs(dcy);
const cut = last >= maxiter;
let taken = kept === null;
let m = 0;
let dx = 0;
let dy = 0;
let minR2 = Infinity;
let count = -1;
let wx = 0;
let wy = 0;
let phase = 0;
let n = 1;
if (from !== null) {
n = from[0];
m = from[1];
dx = from[2];
dy = from[3];
minR2 = from[4];
phase = from[5];
}
for (; n <= maxiter; n++) {
let o = -1;
let k = 0;
let decided = cut && m + 4 > last;
const norm = Math.abs(dx) + Math.abs(dy);
if (norm < reach && m > 0) {
const tz = m - 1 === 0 ? 31 : 31 - Math.clz32((m - 1) & -(m - 1));
const top = Math.min(tz - 1, top0);
for (; k <= top; k++) {
const l = 2 << k;
if (m + l > last || n - 1 + l > maxiter) {
if (cut || n - 1 + l > maxiter) decided = true;
break;
}
const table = levels[k];
const at = ((m - 1) >> (k + 1)) * ENTRY;
if (at >= table.length) {
if (cut) decided = true;
break;
}
if (!(norm < table[at + 8] - table[at + 10] * dcNorm)) break;
o = at;
}
if (k > top && top < tz - 1 && cut && m + (4 << top) > last) decided = true;
}
if (o >= 0 ? cut && m + (1 << k) >= last : cut && m + 1 >= last) decided = true;
if (decided && !taken) {
taken = true;
save(kept, n, m, dx, dy, minR2, phase);
}
if (o >= 0) {
const table = levels[k - 1];
const l = 1 << k;
const sx = table[o] * dx + table[o + 1] * dy + table[o + 4] * dcx + table[o + 5] * dcy;
dy = table[o + 2] * dx + table[o + 3] * dy + table[o + 6] * dcx + table[o + 7] * dcy;
dx = sx;
const trap = table[o + 9];
if (trap * trap < minR2) minR2 = trap * trap;
m += l;
n += l - 1;
phase = (phase + l) % period;
} else {
const zx = X[m];
const zy = Y[m];
let ex = 0;
let ey = 0;
STEP
dx = ex;
dy = ey;
m++;
if (++phase === period) phase = 0;
}
wx = X[m] + dx;
wy = Y[m] + dy;
const r2 = wx * wx + wy * wy;
if (r2 < minR2) minR2 = r2;
if (!(r2 <= limit)) {
count = n;
break;
}
if (phase === 0 && (m >= last || r2 < dx * dx + dy * dy)) {
dx = wx;
dy = wy;
m = 0;
} else if (m >= last) {
if (phase > last) break;
dx = wx - X[phase];
dy = wy - Y[phase];
m = phase;
}
}
if (!taken) {
if (count < 0 && n > maxiter) save(kept, n, m, dx, dy, minR2, phase);
else kept[0] = 0;
}
result.count = count;
result.zx = wx;
result.zy = wy;
result.minR2 = minR2;
return count;
};`;

/** No BLA levels: the loops' `levels` when a point has no table. */
const NO_LEVELS: readonly Float64Array[] = [];

/**
 * The escape count of the point at offset (dcx, dcy) from the view's center, by perturbation about `orbit`,
 * z₀ = 0: the first n in 1..maxiter with |z_n| > bailout, else −1. With `bla` (`mapBla.ts`, built for this
 * orbit), a step from a reference index m takes the longest skip whose radius holds |δ| (in the 1-norm,
 * which bounds the 2-norm, as |δc|'s does; R itself is kept unsquared so it does not underflow).
 */
export function perturbMapPoint(
  steps: readonly DeltaStep[],
  orbit: MapOrbit,
  dcx: number,
  dcy: number,
  maxiter: number,
  bailout: number,
  result: MapPointResult = { count: -1, zx: 0, zy: 0, minR2: Infinity },
  bla?: MapBla,
  keep: MapPointKeep = NO_KEEP,
): number {
  const limit = bailout * bailout;
  const levels = bla?.levels ?? NO_LEVELS;
  // no skip from any index holds a δ this large (`MapBla.reach`): most steps of a pixel far from its
  // reference try none
  const reach = levels.length > 0 ? bla!.reach : 0;
  const loop = pointLoopOf(steps);
  if (loop) {
    const [cx, cy] = orbit.c;
    const [ox, oy] = orbit.offset;
    return loop(
      orbit.x,
      orbit.y,
      cx,
      cy,
      orbit.length - 1,
      levels,
      reach,
      dcx - ox,
      dcy - oy,
      maxiter,
      limit,
      result,
      keep.from,
      keep.kept,
    );
  }
  const period = steps.length;
  const out = new Float64Array(2);
  const [cx, cy] = orbit.c;
  const last = orbit.length - 1;
  // the point's offset from the reference, which need not be the view's center
  dcx -= orbit.offset[0];
  dcy -= orbit.offset[1];
  // an orbit that ran to the limit without escaping: a higher limit's runs on, with a longer table
  const cut = last >= maxiter;
  const { from, kept } = keep;
  let taken = kept === null;
  let m = from ? from[1]! : 0;
  let dx = from ? from[2]! : 0;
  let dy = from ? from[3]! : 0;
  let minR2 = from ? from[4]! : Infinity;
  let count = -1;
  let zx = 0;
  let zy = 0;
  const dcNorm = Math.abs(dcx) + Math.abs(dcy);
  const X = orbit.x;
  const Y = orbit.y;
  // (n − 1) mod period, the step about to apply, kept as a counter
  let phase = from ? from[5]! : 0;
  let n = from ? from[0]! : 1;
  for (; n <= maxiter; n++) {
    let o = -1;
    let k = 0;
    // whether the limit decides this step (`MAP_STATE`): near a cut orbit's end, or a skip it refuses
    let decided = cut && m + 4 > last;
    const norm = Math.abs(dx) + Math.abs(dy);
    if (norm < reach && m > 0) {
      // up the levels whose grid m − 1 lies on while the radius holds δ: a longer skip from the same start
      // has a radius no larger (it merges the shorter one first), so the first failure ends the search
      const tz = m - 1 === 0 ? 31 : 31 - Math.clz32((m - 1) & -(m - 1));
      const top = Math.min(tz - 1, levels.length - 1);
      for (; k <= top; k++) {
        const l = 2 << k;
        if (m + l > last || n - 1 + l > maxiter) {
          if (cut || n - 1 + l > maxiter) decided = true;
          break;
        }
        const table = levels[k]!;
        const at = ((m - 1) >> (k + 1)) * ENTRY;
        // an entry or a level a cut orbit's table lacks, a longer one's may have
        if (at >= table.length) {
          if (cut) decided = true;
          break;
        }
        if (!(norm < table[at + 8]! - table[at + 10]! * dcNorm)) break;
        o = at;
      }
      // past the table's last level: the next one's skip, where it would cross a cut orbit's end
      if (k > top && top < tz - 1 && cut && m + (4 << top) > last) decided = true;
    }
    // a move to a cut orbit's end: there it rebases or rejoins, where a longer orbit goes on
    if (o >= 0 ? cut && m + (1 << k) >= last : cut && m + 1 >= last) decided = true;
    if (decided && !taken) {
      taken = true;
      kept!.set([n, m, dx, dy, minR2, phase]);
    }
    if (o >= 0) {
      const table = levels[k - 1]!;
      const l = 1 << k;
      const ex = table[o]! * dx + table[o + 1]! * dy + table[o + 4]! * dcx + table[o + 5]! * dcy;
      dy = table[o + 2]! * dx + table[o + 3]! * dy + table[o + 6]! * dcx + table[o + 7]! * dcy;
      dx = ex;
      const trap = table[o + 9]!;
      if (trap * trap < minR2) minR2 = trap * trap;
      m += l;
      n += l - 1;
      phase = (phase + l) % period;
    } else {
      steps[phase]!(X[m]!, Y[m]!, dx, dy, cx, cy, dcx, dcy, out);
      dx = out[0]!;
      dy = out[1]!;
      m++;
      if (++phase === period) phase = 0;
    }
    zx = X[m]! + dx;
    zy = Y[m]! + dy;
    const r2 = zx * zx + zy * zy;
    if (r2 < minR2) minR2 = r2;
    // past the bailout, or not finite
    if (!(r2 <= limit)) {
      count = n;
      break;
    }
    // Rebase onto the reference's start where z is smaller than δ: there δ = z loses nothing. A hybrid
    // rebases only at phase 0 (its steps restart there); a reference that ends elsewhere is rejoined at the
    // same phase, z = Z_p + δ, which keeps only z's absolute precision (a lasting reference avoids it).
    if (phase === 0 && (m >= last || r2 < dx * dx + dy * dy)) {
      dx = zx;
      dy = zy;
      m = 0;
    } else if (m >= last) {
      if (phase > last) break;
      dx = zx - X[phase]!;
      dy = zy - Y[phase]!;
      m = phase;
    }
  }
  if (!taken) {
    // at the limit with no step it decided: its state there; else the point ends alike at any limit
    if (count < 0 && n > maxiter) kept!.set([n, m, dx, dy, minR2, phase]);
    else kept![0] = 0;
  }
  result.count = count;
  result.zx = zx;
  result.zy = zy;
  result.minR2 = minR2;
  return count;
}
