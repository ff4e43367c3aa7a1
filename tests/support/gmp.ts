import type { GMPFunctions, mpfr_rnd_t } from 'gmp-wasm';

/**
 * gmp-wasm for the ground-truth scripts and the orbit benchmark: loading it, and escape counts by direct
 * iteration in MPFR at the pixel contract of `shared/reference/README.md` (the ground truth of the reference
 * fixtures). Browser-safe: nothing here imports Node modules (the orbit benchmark loads it in a Worker).
 */

/** MPFR_RNDN (round to nearest) is 0 in mpfr.h; a type-only import keeps gmp-wasm out of this module's load. */
export const RNDN: mpfr_rnd_t = 0;

/** gmp-wasm loaded, with the wall time of the module import and of the wasm compile + instantiate. */
export interface LoadedGmp {
  readonly binding: GMPFunctions;
  readonly importMs: number;
  readonly initMs: number;
}

/** Loads and instantiates gmp-wasm (the wasm ships inside the module: nothing else is fetched), timed. */
export async function loadGmpTimed(): Promise<LoadedGmp> {
  const start = performance.now();
  const { init } = await import('gmp-wasm');
  const imported = performance.now();
  const binding = (await init()).binding;
  return { binding, importMs: imported - start, initMs: performance.now() - imported };
}

/** Loads and instantiates gmp-wasm. */
export async function loadGmp(): Promise<GMPFunctions> {
  return (await loadGmpTimed()).binding;
}

/**
 * The maps the ground truth writes out by hand (independent of the code it checks), all from z0 = 0 on the
 * parameter plane: Mandelbrot z ← z² + c (or the multibrot z^p + c, `MpfrView.power`), Burning Ship
 * z ← (|Re z| + i|Im z|)² + c, Tricorn z ← conj(z)² + c, and a hybrid of two Mandelbrot steps then one
 * Burning Ship step.
 */
export type MpfrMap = 'mandelbrot' | 'burningShip' | 'tricorn' | 'mandelbrotBurningShip';

/** A view in the reference format (rotation 0). */
export interface MpfrView {
  readonly map: MpfrMap;
  readonly center: readonly [string, string];
  readonly scale: string;
  readonly width: number;
  readonly height: number;
  readonly maxiter: number;
  readonly bailout: number;
  /** the multibrot z ← z^power + c in place of z² + c (the `mandelbrot` map only; 2 when absent) */
  readonly power?: number;
}

export interface MpfrCounter {
  /**
   * The count at pixel (i, j) of the view moved by (dx, dy) thousandths of a pixel: the first n in
   * 1..maxiter with |z(n)| > bailout, else −1.
   */
  at(i: number, j: number, dx: number, dy: number): number;
  /** frees the MPFR variables */
  clear(): void;
}

/** Bits of precision for a view: `margin` beyond the pixel size. */
export function viewPrecision(view: Pick<MpfrView, 'scale' | 'height'>, margin: number): number {
  return Math.ceil(-Math.log2(Number(view.scale) / view.height)) + margin;
}

/** Escape counts of a view's pixels, iterated directly in MPFR at `prec` bits. */
/** `count` MPFR variables of `prec` bits, and the call that frees them all. */
export function mpfrVars(g: GMPFunctions, count: number, prec: number): { vars: number[]; clear(): void } {
  const vars = Array.from({ length: count }, () => {
    const p = g.mpfr_t();
    g.mpfr_init2(p, prec);
    return p;
  });
  const clear = () => {
    for (const p of vars) {
      g.mpfr_clear(p);
      g.mpfr_t_free(p);
    }
  };
  return { vars, clear };
}

export function mpfrCounter(g: GMPFunctions, view: MpfrView, prec: number): MpfrCounter {
  const { vars, clear } = mpfrVars(g, 13, prec);
  const [x, y, cx, cy, xx, yy, xy, r2, px, py, rx, ry, t] = vars as [
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
    number,
  ];
  const limit = view.bailout * view.bailout;
  const power = view.power ?? 2;
  if (power !== 2 && (view.map !== 'mandelbrot' || !Number.isInteger(power) || power < 2)) {
    throw new Error(`power ${power}: only the mandelbrot map takes a power, an integer ≥ 2`);
  }
  /** z ← z^power + c by repeated complex multiplication (each product rounded once at `prec` bits) */
  const multibrotStep = () => {
    g.mpfr_set(rx, x, RNDN);
    g.mpfr_set(ry, y, RNDN);
    for (let k = 1; k < power; k++) {
      // (rx + i·ry)·(x + i·y)
      g.mpfr_mul(t, rx, x, RNDN);
      g.mpfr_mul(xx, ry, y, RNDN);
      g.mpfr_sub(t, t, xx, RNDN);
      g.mpfr_mul(xy, rx, y, RNDN);
      g.mpfr_mul(yy, ry, x, RNDN);
      g.mpfr_add(ry, xy, yy, RNDN);
      g.mpfr_set(rx, t, RNDN);
    }
    g.mpfr_add(x, rx, cx, RNDN);
    g.mpfr_add(y, ry, cy, RNDN);
  };
  /** the step of the map, in place; `k` is the 0-based step number (for the hybrid's phase) */
  const step = (k: number) => {
    if (power !== 2) {
      multibrotStep();
      return;
    }
    const ship = view.map === 'burningShip' || (view.map === 'mandelbrotBurningShip' && k % 3 === 2);
    g.mpfr_sqr(xx, x, RNDN);
    g.mpfr_sqr(yy, y, RNDN);
    g.mpfr_mul(xy, x, y, RNDN);
    if (ship) g.mpfr_abs(xy, xy, RNDN);
    g.mpfr_mul_2ui(xy, xy, 1, RNDN);
    if (view.map === 'tricorn') g.mpfr_neg(xy, xy, RNDN);
    // (mandelbrot: neither fold nor conjugate)
    g.mpfr_sub(x, xx, yy, RNDN);
    g.mpfr_add(x, x, cx, RNDN);
    g.mpfr_add(y, xy, cy, RNDN);
  };
  const count = (): number => {
    g.mpfr_set_d(x, 0, RNDN);
    g.mpfr_set_d(y, 0, RNDN);
    for (let n = 1; n <= view.maxiter; n++) {
      step(n - 1);
      g.mpfr_sqr(xx, x, RNDN);
      g.mpfr_sqr(yy, y, RNDN);
      g.mpfr_add(r2, xx, yy, RNDN);
      if (g.mpfr_cmp_d(r2, limit) > 0) return n;
    }
    return -1;
  };
  const at = (i: number, j: number, dx: number, dy: number): number => {
    // u = (2i + 1 − W + 2dx/1000)·scale / (2H), v = (H − 2j − 1 − 2dy/1000)·scale / (2H); rotation 0
    g.mpfr_set_string(px, view.scale, 10, RNDN);
    g.mpfr_mul_si(px, px, 1000 * (2 * i + 1 - view.width) + 2 * dx, RNDN);
    g.mpfr_div_ui(px, px, 2000 * view.height, RNDN);
    g.mpfr_set_string(py, view.scale, 10, RNDN);
    g.mpfr_mul_si(py, py, 1000 * (view.height - 2 * j - 1) + 2 * dy, RNDN);
    g.mpfr_div_ui(py, py, 2000 * view.height, RNDN);
    g.mpfr_set_string(cx, view.center[0], 10, RNDN);
    g.mpfr_add(cx, cx, px, RNDN);
    g.mpfr_set_string(cy, view.center[1], 10, RNDN);
    g.mpfr_add(cy, cy, py, RNDN);
    return count();
  };
  return { at, clear };
}
