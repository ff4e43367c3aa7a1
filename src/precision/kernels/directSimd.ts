/**
 * The direct phase of two pixels at once in WebAssembly SIMD: one f64x2 lane a pixel, the arithmetic of
 * `directSteps` (`doubleRows.ts`) operation for operation, so both round alike (IEEE sums, products and
 * quotients; comparisons and selections in place of branches). A few hundred bytes assembled here, so the
 * build needs no WebAssembly toolchain.
 *
 * Memory: `DIRECT_SLOTS` f64x2 slots from address 0, pixel a in the low lane, b in the high one: z (x, y),
 * D (x, y), |z|², β², the largest weight, the trap, c's low part (x, y), then constants in both lanes: the
 * derivative's 1 (or 0), c's high part (x, y), the per-step budget, the bailout². `pair(n)` runs at most n
 * steps, as long as neither pixel's next step is refused or escapes, writes the state back and returns
 * the steps taken.
 */
export const DIRECT_SLOTS = [
  'wx',
  'wy',
  'Dx',
  'Dy',
  'r2',
  'beta2',
  'worst',
  'trap2',
  'cx',
  'cy',
  'one',
  'chx',
  'chy',
  'perStep',
  'b2',
] as const;
type Slot = (typeof DIRECT_SLOTS)[number];
/** the slots the loop changes, written back */
const CHANGED: readonly Slot[] = ['wx', 'wy', 'Dx', 'Dy', 'r2', 'beta2', 'worst', 'trap2'];
const TEMPS = ['two', 'w36', 'nx', 'ny', 'x', 'y', 'next', 'e2', 'dd', 'w'] as const;
type Local = Slot | (typeof TEMPS)[number];
const LOCALS: readonly Local[] = [...DIRECT_SLOTS, ...TEMPS];

/** a direct step's β² weight on |z|⁴ + |z'|²: (3u|z|² + 2u|z'|)² a component, doubled */
export const DIRECT_WEIGHT = 36;

export interface DirectSimd {
  /** the memory, as doubles: slot s of pixel l at 2s + l */
  readonly state: Float64Array;
  readonly pair: (n: number) => number;
}

function leb(n: number): number[] {
  const out: number[] = [];
  do {
    let b = n & 0x7f;
    n >>>= 7;
    if (n) b |= 0x80;
    out.push(b);
  } while (n);
  return out;
}

const SIMD = 0xfd;
const OP = {
  load: 0,
  store: 11,
  splat: 20,
  lt: 73,
  gt: 74,
  le: 75,
  and: 78,
  bitselect: 82,
  allTrue: 195,
  add: 240,
  sub: 241,
  mul: 242,
  div: 243,
} as const;

/** The module's bytes: (func (param n i32) (result i32)) exported as `pair`, its memory as `mem`. */
function moduleBytes(): Uint8Array<ArrayBuffer> {
  // locals: 0 n, 1 k (i32), then the v128 ones
  const at = (name: Local) => 2 + LOCALS.indexOf(name);
  const get = (name: Local) => [0x20, ...leb(at(name))];
  const set = (name: Local) => [0x21, ...leb(at(name))];
  const v = (op: keyof typeof OP) => [SIMD, ...leb(OP[op])];
  const address = (slot: number) => [4, ...leb(16 * slot)];
  const f64 = (x: number) => [0x44, ...new Uint8Array(new Float64Array([x]).buffer)];
  const expr = (...parts: (number | number[])[]) => parts.flat();
  const body = expr(
    ...DIRECT_SLOTS.map((s, i) => expr(0x41, 0, v('load'), address(i), set(s))),
    f64(2),
    v('splat'),
    set('two'),
    f64(DIRECT_WEIGHT),
    v('splat'),
    set('w36'),
    [0x02, 0x40, 0x03, 0x40], // block, loop
    [0x20, 1, 0x20, 0, 0x4e, 0x0d, 1], // k >= n: out
    // nx = 2·(wx·Dx − wy·Dy) + one, ny = 2·(wx·Dy + wy·Dx)
    expr(get('two'), get('wx'), get('Dx'), v('mul'), get('wy'), get('Dy'), v('mul'), v('sub'), v('mul')),
    expr(get('one'), v('add'), set('nx')),
    expr(
      get('two'),
      get('wx'),
      get('Dy'),
      v('mul'),
      get('wy'),
      get('Dx'),
      v('mul'),
      v('add'),
      v('mul'),
      set('ny'),
    ),
    // x = wx·wx − wy·wy + cx + chx, y = 2·wx·wy + cy + chy
    expr(get('wx'), get('wx'), v('mul'), get('wy'), get('wy'), v('mul'), v('sub')),
    expr(get('cx'), v('add'), get('chx'), v('add'), set('x')),
    expr(
      get('two'),
      get('wx'),
      v('mul'),
      get('wy'),
      v('mul'),
      get('cy'),
      v('add'),
      get('chy'),
      v('add'),
      set('y'),
    ),
    // next = x² + y², e2 = 36·(r2² + next), dd = |n|²
    expr(get('x'), get('x'), v('mul'), get('y'), get('y'), v('mul'), v('add'), set('next')),
    expr(get('w36'), get('r2'), get('r2'), v('mul'), get('next'), v('add'), v('mul'), set('e2')),
    expr(get('nx'), get('nx'), v('mul'), get('ny'), get('ny'), v('mul'), v('add'), set('dd')),
    // both taken (e2 < perStep·dd) and inside (next ≤ b2), else out before the step
    expr(get('e2'), get('perStep'), get('dd'), v('mul'), v('lt'), get('next'), get('b2'), v('le'), v('and')),
    [SIMD, ...leb(OP.allTrue), 0x45, 0x0d, 1],
    // w = e2/dd, β² += w, worst = w > worst ? w : worst
    expr(get('e2'), get('dd'), v('div'), set('w'), get('beta2'), get('w'), v('add'), set('beta2')),
    expr(get('w'), get('worst'), get('w'), get('worst'), v('gt'), v('bitselect'), set('worst')),
    expr(get('nx'), set('Dx'), get('ny'), set('Dy'), get('x'), set('wx'), get('y'), set('wy')),
    expr(get('next'), set('r2')),
    // trap = r2 < trap ? r2 : trap
    expr(get('r2'), get('trap2'), get('r2'), get('trap2'), v('lt'), v('bitselect'), set('trap2')),
    [0x20, 1, 0x41, 1, 0x6a, 0x21, 1, 0x0c, 0, 0x0b, 0x0b], // k++, again; end loop, block
    ...CHANGED.map((s) => expr(0x41, 0, get(s), v('store'), address(DIRECT_SLOTS.indexOf(s)))),
    [0x20, 1, 0x0b],
  );
  const code = [2, 1, 0x7f, ...leb(LOCALS.length), 0x7b, ...body];
  const section = (id: number, bytes: number[]) => [id, ...leb(bytes.length), ...bytes];
  const name = (s: string) => [s.length, ...Array.from(s, (ch) => ch.charCodeAt(0))];
  return new Uint8Array([
    ...[0, 0x61, 0x73, 0x6d, 1, 0, 0, 0],
    ...section(1, [1, 0x60, 1, 0x7f, 1, 0x7f]),
    ...section(3, [1, 0]),
    ...section(5, [1, 0, 1]),
    ...section(7, [2, ...name('pair'), 0, 0, ...name('mem'), 2, 0]),
    ...section(10, [1, ...leb(code.length), ...code]),
  ]);
}

let instance: DirectSimd | null | undefined;

/** The SIMD pair, or null where WebAssembly SIMD is missing (the JavaScript pair serves then). */
export function directSimd(): DirectSimd | null {
  if (instance !== undefined) return instance;
  instance = null;
  if (typeof WebAssembly === 'undefined') return instance;
  const bytes = moduleBytes();
  if (!WebAssembly.validate(bytes)) return instance;
  const exports = new WebAssembly.Instance(new WebAssembly.Module(bytes)).exports;
  const mem = exports.mem as WebAssembly.Memory;
  instance = { state: new Float64Array(mem.buffer), pair: exports.pair as (n: number) => number };
  return instance;
}
