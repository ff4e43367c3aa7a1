import { describe, expect, it } from 'vitest';
import {
  casePlane,
  caseOrbit,
  referenceCase,
  referenceCases,
  SEAHORSE,
  seahorseTarget,
  type CaseView,
} from '../../support/referenceCases.ts';
import { decimalToFixed, fixedToNumber, numberToFixed } from '../../../src/precision/numbers/bigFixed.ts';
import { buildBla } from '../../../src/precision/bla/linearBla.ts';
import { BACKWARD_LIMIT } from '../../../src/precision/pipeline/limits.ts';
import { deepPlan } from '../../../src/precision/pipeline/plan.ts';
import {
  correctFlagged,
  correctWithDoubles,
  doubleDeltaChannels,
} from '../../../src/precision/pipeline/doubleDeltas.ts';
import { maxOffsetLog2, pixelGeometry, pixelOffset } from '../../../src/precision/pipeline/view.ts';
import { buildQuadBla, type QuadBla } from '../../../src/precision/bla/quadBla.ts';
import { perturbPixel } from '../../../src/precision/kernels/pixelMirror.ts';
import { renderRows } from '../../../src/precision/pipeline/rowPool.ts';
import { directConstant, type RowsJob } from '../../../src/precision/kernels/rowsJob.ts';
import {
  CHECKPOINT,
  perturbRange,
  perturbRows,
  type DirectPairs,
} from '../../../src/precision/kernels/doubleRows.ts';
import { directSimd } from '../../../src/precision/kernels/directSimd.ts';
import { plainBla, rowsOrbits, type BlaRadius } from '../../../src/precision/bla/plain.ts';

/** A view's orbit and tables (linear; quadratic on first use), built once per view and power: tests only read them. */
function buildView(c: CaseView, power: number) {
  const { view, geometry: g, orbit } = caseOrbit(c, 0, power);
  const logMaxDc = maxOffsetLog2(c.width, c.height, g);
  const mandel = c.fractal === 'mandelbrot';
  const main = buildBla(orbit.main, mandel, logMaxDc, power);
  const rebase = orbit.rebase === orbit.main ? main : buildBla(orbit.rebase, mandel, logMaxDc, power);
  const plain = rowsOrbits(orbit);
  let quad: { main: QuadBla | null; rebase: QuadBla | null } | undefined;
  const quadTables = () => {
    const of = (o: typeof plain.main) => buildQuadBla(o, mandel, logMaxDc, c.bailout);
    if (!quad) {
      const m = of(plain.main);
      quad = { main: m, rebase: plain.rebase === plain.main ? m : of(plain.rebase) };
    }
    return quad;
  };
  return { view, g, orbit, mandel, main, rebase, plain, quadTables };
}

const views = new Map<string, ReturnType<typeof buildView>>();
function builtView(c: CaseView, power: number): ReturnType<typeof buildView> {
  const key = JSON.stringify([c, power]);
  let v = views.get(key);
  if (!v) views.set(key, (v = buildView(c, power)));
  return v;
}

/** A view's rows job and what `perturbPixel` needs to iterate the same pixels. */
function setup(c: CaseView, radius: BlaRadius | 'none', power = 2, direct = true, quadratic = false) {
  const { view, g, orbit: powered, mandel, main, rebase, plain, quadTables } = builtView(c, power);
  const blaOf = (t: typeof main) => (radius === 'none' ? null : plainBla(t, radius));
  // the whole pass's tables (doubleDeltas.ts): quadratic where built, the linear ones left out there
  const { main: quadMain, rebase: quadRebase } = quadratic ? quadTables() : { main: null, rebase: null };
  const job: RowsJob = {
    parameterPlane: mandel,
    power,
    maxiter: c.maxiter,
    bailout: c.bailout,
    width: c.width,
    height: c.height,
    pixel: g.mant * 2 ** g.exp,
    cos: g.cos,
    sin: g.sin,
    main: plain.main,
    rebase: plain.rebase,
    blaMain: quadMain ? null : blaOf(main),
    blaRebase: quadRebase ? null : blaOf(rebase),
    quadMain,
    quadRebase,
    keepTrap: true,
    constant: directConstant(casePlane(c), c.center, c.c ? [Number(c.c[0]), Number(c.c[1])] : undefined),
    direct,
  };
  const params = { plane: casePlane(c), power, maxiter: c.maxiter, bailout: c.bailout };
  const options = {
    ...(radius === 'strict' ? { bla: { main, rebase } } : {}),
    pixel: { mant: g.mant, exp: g.exp },
  };
  const mirror = (i: number, j: number) =>
    perturbPixel(powered, params, pixelOffset(view, g, i, j), 'f64', options);
  return { job, mirror, view, orbit: powered, tables: { main, rebase } };
}

/** The whole image through the loose pass: direct phase on or off, quadratic table or the linear one. */
function render(c: CaseView, direct: boolean, quadratic = false) {
  const { job } = setup(c, 'loose', 2, direct, quadratic);
  const out = new Float32Array(c.width * c.height * 4);
  return { r: perturbRows(job, 0, c.height, out), out };
}

/** No pixel flips in or out between two renders, and more than `agree` of the counts are equal. */
function expectAgrees(c: CaseView, a: Float32Array, b: Float32Array, agree: number): void {
  let same = 0;
  for (let p = 0; p < c.width * c.height; p++) {
    if (a[4 * p] === b[4 * p]) same++;
    expect(a[4 * p + 1], `pixel ${p}`).toBe(b[4 * p + 1]);
  }
  expect(same / (c.width * c.height)).toBeGreaterThan(agree);
}

function small(id: string, width = 24, height = 14, maxiter?: number): CaseView {
  const c = referenceCase(id);
  return { ...c, width, height, maxiter: maxiter ?? c.maxiter };
}

/** A deep cubic Julia view: z ← z³ + i/2 beside its repelling fixed point z* ≈ 1.0652 − 0.2119i (|3z*²| ≈ 3.5). */
const JULIA3: CaseView = {
  fractal: 'julia',
  c: ['0', '0.5'],
  center: ['1.065241302353329', '-0.21192689953489163'],
  scale: '1e-30',
  width: 24,
  height: 14,
  maxiter: 2000,
  bailout: 2,
};

/** Every array a range over the whole image gives (channels, reaches, checkpoints) and its statistics. */
function runRange(job: RowsJob, pairs: DirectPairs) {
  const n = job.width * job.height;
  const out = new Float32Array(n * 4);
  const reach = new Float32Array(n);
  const checkpoints = new Float64Array(n * CHECKPOINT);
  const r = perturbRange(job, 0, n, out, reach, checkpoints, undefined, pairs);
  return { r, out, reach, checkpoints };
}

/** The job's image in WebAssembly SIMD and JavaScript pairs equals one pixel at a time; that one's arrays. */
function expectPairsAlike(job: RowsJob) {
  const single = runRange(job, 'none');
  for (const pairs of ['simd', 'scalar'] as const) {
    const paired = runRange(job, pairs);
    expect(paired.r, pairs).toEqual(single.r);
    expect(paired.out, pairs).toEqual(single.out);
    expect(paired.reach, pairs).toEqual(single.reach);
    expect(paired.checkpoints, pairs).toEqual(single.checkpoints);
  }
  return single;
}

describe('double-delta rows against the per-pixel mirror', () => {
  const views: [string, CaseView, number][] = [
    ['seahorse 1e-14', small('pub-seahorse-1e-14'), 2],
    ['m41 1e-50', small('pub-m41-1e-50'), 2],
    ['cusp 1e-14', small('pub-cusp-1e-14', 12, 8), 2],
    ['Julia', small('pub-julia'), 2],
    [
      'multibrot p = 3',
      { ...small('pub-full', 20, 12), maxiter: 300, center: ['0.5', '0.6'], scale: '1e-3' },
      3,
    ],
    // beside the repelling fixed point of z³ + i/2: its table has no δc term (B = 0), the rebase orbit its own
    ['Julia p = 3, 1e-30', JULIA3, 3],
  ];
  for (const radius of ['strict', 'none'] as const) {
    for (const [name, c, power] of views) {
      it(`${name}, ${radius === 'none' ? 'no BLA' : 'strict BLA'}: the same counts, nu and trap`, () => {
        // perturbation to the end: the direct phase rounds differently from the mirror
        const { job, mirror } = setup(c, radius, power, false);
        const out = new Float32Array(c.width * c.height * 4);
        const r = perturbRows(job, 0, c.height, out);
        expect(r.flagged).toBe(0);
        let escaped = 0;
        for (let j = 0; j < c.height; j++) {
          for (let i = 0; i < c.width; i++) {
            const o = (j * c.width + i) * 4;
            const m = mirror(i, j);
            expect(out[o], `pixel ${i},${j}`).toBe(m.count);
            expect(out[o + 1]).toBe(m.cls);
            if (m.count >= 0) {
              escaped++;
              // nu is stored as float32
              expect(Math.abs(out[o + 2]! - m.nu)).toBeLessThan(1e-6 * m.nu + 1e-6);
            }
            expect(out[o + 3]).toBeCloseTo(m.trap, 5);
          }
        }
        expect(escaped).toBeGreaterThan(0);
      });
    }
  }

  it('rows can be computed in any batches: the same pixels as one call', () => {
    const c = small('pub-seahorse-1e-14');
    const { job } = setup(c, 'loose');
    const whole = new Float32Array(c.width * c.height * 4);
    perturbRows(job, 0, c.height, whole);
    const part = new Float32Array(3 * c.width * 4);
    perturbRows(job, 5, 8, part);
    expect(part).toEqual(whole.subarray(5 * c.width * 4, 8 * c.width * 4));
  });
});

describe('listed pixels and their correction', () => {
  const c = small('pub-seahorse-1e-14', 32, 18);
  it('a job that lists pixels computes those, in list order, as the whole image does', () => {
    const { job } = setup(c, 'loose');
    const whole = new Float32Array(c.width * c.height * 4);
    perturbRows(job, 0, c.height, whole);
    const only = Int32Array.from([0, 33, 200, 575, 17]);
    const out = new Float32Array(only.length * 4);
    perturbRange({ ...job, only }, 0, only.length, out);
    only.forEach((p, q) => expect(out.subarray(4 * q, 4 * q + 4)).toEqual(whole.subarray(4 * p, 4 * p + 4)));
  });
  it('flagged pixels are recomputed with the strict radii and unmarked; the rest stay as they were', async () => {
    const loose = setup(c, 'loose');
    const strict = setup(c, 'strict', 2, false);
    const pixels = new Float32Array(c.width * c.height * 4);
    perturbRows(loose.job, 0, c.height, pixels);
    const strictImage = new Float32Array(c.width * c.height * 4);
    perturbRows(strict.job, 0, c.height, strictImage);
    const before = pixels.slice();
    // as a loose pass would mark pixels whose skips dropped too much
    const marked = [3, 40, 41, 300];
    for (const p of marked) pixels[4 * p + 1]! += 2;
    const r = await correctFlagged(pixels, loose.job, () => ({
      main: strict.job.blaMain,
      rebase: strict.job.blaRebase,
    }));
    expect(r.corrected).toBe(marked.length);
    expect(r.backwardMax).toBeLessThan(BACKWARD_LIMIT);
    for (let p = 0; p < c.width * c.height; p++) {
      const want = marked.includes(p) ? strictImage : before;
      expect(pixels.subarray(4 * p, 4 * p + 4)).toEqual(want.subarray(4 * p, 4 * p + 4));
    }
  });
});

describe('loose BLA radii', () => {
  it('skip far more iterations at 1e-30 than the strict ones, and count their truncation in β', () => {
    const c: CaseView = {
      fractal: 'mandelbrot',
      center: SEAHORSE,
      scale: '1e-30',
      width: 16,
      height: 9,
      maxiter: 200_000,
      bailout: 2,
    };
    const run = (radius: BlaRadius) => {
      const { job } = setup(c, radius, 2, false);
      const out = new Float32Array(c.width * c.height * 4);
      return perturbRows(job, 0, c.height, out);
    };
    const strict = run('strict');
    const loose = run('loose');
    // every pixel needs ≥ 29,926 iterations here
    expect(strict.steps / (c.width * c.height)).toBeLessThan(29_926);
    expect(loose.steps).toBeLessThan(strict.steps / 3);
    expect(loose.backwardMax).toBeGreaterThan(strict.backwardMax * 100);
    expect(loose.backwardMax).toBeLessThan(BACKWARD_LIMIT);
  });

  it('of z³ + c on the dynamical plane (no δc term, rebases to the critical orbit) skip most steps and keep the counts', () => {
    const run = (radius: BlaRadius | 'none') => {
      const { job } = setup(JULIA3, radius, 3);
      const out = new Float32Array(JULIA3.width * JULIA3.height * 4);
      return { r: perturbRows(job, 0, JULIA3.height, out), out };
    };
    const plain = run('none');
    const loose = run('loose');
    expect(loose.r.flagged).toBe(0);
    expect(loose.r.steps).toBeLessThan(plain.r.steps / 2);
    expectAgrees(JULIA3, loose.out, plain.out, 0.95);
  });

  // stiff powers inside an attracting fixed point (multiplier ≈ 0.6): A = p·Z^(p−1) spans many binades a step,
  // and a skip's product shrinks below the double range over the orbit
  for (const [power, center] of [
    [5, ['0.5732018934753635', '0.1773121239968037']],
    [32, ['0.8598028402130454', '0.2659681859952056']],
  ] as const) {
    it(`of z^${power} + c inside its set at 1e-14: finite entries, skips nearly every step, nothing escapes`, () => {
      const c: CaseView = {
        fractal: 'mandelbrot',
        center,
        scale: '1e-14',
        width: 24,
        height: 14,
        maxiter: 3000,
        bailout: 2,
      };
      const run = (radius: BlaRadius | 'none') => {
        const { job, tables } = setup(c, radius, power);
        const out = new Float32Array(c.width * c.height * 4);
        return { r: perturbRows(job, 0, c.height, out), out, tables };
      };
      const plain = run('none');
      const loose = run('loose');
      const t = loose.tables.main;
      expect(t.levels).toBeGreaterThan(5);
      for (const arr of [t.ax, t.ay, t.bx, t.by, t.logR32])
        expect(arr.every((v) => !Number.isNaN(v))).toBe(true);
      expect(loose.out.some((v) => Number.isNaN(v))).toBe(false);
      expect(loose.r.flagged).toBe(0);
      expect(loose.r.steps).toBeLessThan(0.05 * plain.r.steps);
      expectAgrees(c, loose.out, plain.out, 0.999);
      for (let k = 0; k < c.width * c.height; k++) expect(loose.out[4 * k]).toBe(-1);
    });
  }

  for (const c of referenceCases()) {
    it(`${c.id}: every stable MPFR sample is exact through the whole perturbation-f64 pass`, async () => {
      // the sample pixels only: a 1-row image per sample would change |δc|max, so iterate rows of the view
      const { job, orbit, tables, view } = setup(c, 'loose', 2, true, true);
      const rows = [...new Set(c.samples.filter((s) => s.stable).map((s) => s.j))];
      const out = new Float32Array(c.width * 4);
      let exact = 0;
      let stable = 0;
      for (const j of rows) {
        perturbRows(job, j, j + 1, out);
        for (const s of c.samples.filter((x) => x.stable && x.j === j)) {
          stable++;
          let count = out[s.i * 4]!;
          if (out[s.i * 4 + 1]! >= 2) {
            // flagged: what the correction pass would compute
            const g = pixelGeometry(view);
            const params = { plane: casePlane(c), power: 2, maxiter: c.maxiter, bailout: c.bailout };
            count = perturbPixel(orbit, params, pixelOffset(view, g, s.i, s.j), 'f64', {
              bla: tables,
              pixel: { mant: g.mant, exp: g.exp },
            }).count;
          }
          if (count === s.count) exact++;
        }
      }
      expect(exact).toBe(stable);
    });
  }
});

describe('the direct phase (z² + c once δ is as large as z)', () => {
  it('splits the center into hi + lo doubles exact to 2^-106', () => {
    const center = SEAHORSE;
    const k = directConstant('parameter', center);
    const bits = 200;
    for (const [hi, lo, text] of [
      [k.hx, k.lx, center[0]],
      [k.hy, k.ly, center[1]],
    ] as const) {
      expect(hi).toBe(Number(text));
      const error = decimalToFixed(text, bits) - numberToFixed(hi, bits) - numberToFixed(lo, bits);
      expect(Math.abs(fixedToNumber(error, bits))).toBeLessThan(2 ** -106);
    }
    expect(directConstant('dynamical', center, [-0.8, 0.156])).toEqual({ hx: -0.8, lx: 0, hy: 0.156, ly: 0 });
  });

  const target = seahorseTarget(32, 18);
  // the reference marks ~30 % of its seahorse samples unstable at 1/1000 px: two exact counts of points within
  // β (~1e-3 px) of the pixel may differ there
  for (const [name, c, agree] of [
    ['target 1e-12', target, 0.9],
    ['seahorse 1e-14', small('pub-seahorse-1e-14', 32, 18), 0.8],
    ['seahorse 1e-14, bailout 1e10', { ...small('pub-seahorse-1e-14', 32, 18), bailout: 1e10 }, 0.8],
    ['Julia', small('pub-julia', 32, 18), 0.9],
  ] as const) {
    it(`${name}: many steps direct, counts as perturbation to the end gives them up to β`, () => {
      const on = render(c, true);
      const off = render(c, false);
      expect(off.r.direct).toBe(0);
      expect(on.r.direct / on.r.steps).toBeGreaterThan(0.2);
      expect(on.r.flagged).toBe(0);
      expect(on.r.backwardMax).toBeLessThan(BACKWARD_LIMIT);
      expectAgrees(c, on.out, off.out, agree);
    });
  }

  it('stays out of a parabolic crawl (cusp 1e-14): the derivative never clears the floor', () => {
    const c = small('pub-cusp-1e-14', 16, 9);
    const { job } = setup(c, 'loose');
    const r = perturbRows(job, 0, c.height, new Float32Array(c.width * c.height * 4));
    expect(r.direct).toBe(0);
    expect(r.backwardMax).toBeLessThan(BACKWARD_LIMIT);
  });
});

describe('the direct phase two pixels at a time', () => {
  const run = runRange;

  it('has WebAssembly SIMD here, so the pairs below run in it', () => {
    expect(directSimd()).not.toBeNull();
  });

  const cases: [string, CaseView][] = [
    // pixels escaping in the direct phase, after skips and rebases
    ['seahorse 1e-14 at its limit', small('pub-seahorse-1e-14', 48, 27)],
    // every pixel bounded at the limit, many of them in the direct phase: its checkpoints
    ['seahorse 1e-14 at 3000', small('pub-seahorse-1e-14', 48, 27, 3000)],
    // the dynamical plane (D ← 2zD, c = the fixed c)
    ['Julia', small('pub-julia', 32, 18)],
  ];
  for (const [name, c] of cases) {
    it(`${name}: the channels, reaches and checkpoints of one pixel at a time`, () => {
      const { job } = setup(c, 'loose', 2, true, true);
      const single = expectPairsAlike({ ...job, reach: true, horizon: 2 * c.maxiter });
      expect(single.r.direct).toBeGreaterThan(0);
    });
  }

  it('ends pixels each way: escaped, at the limit in the phase, and resumed from its checkpoint', () => {
    const escaping = run(setup(small('pub-seahorse-1e-14', 48, 27), 'loose', 2, true, true).job, 'simd');
    const pixels = escaping.out.length / 4;
    let escaped = 0;
    for (let p = 0; p < pixels; p++) if (escaping.out[4 * p]! >= 0) escaped++;
    expect(escaped).toBeGreaterThan(pixels / 2);
    const c = small('pub-seahorse-1e-14', 48, 27, 3000);
    const { job } = setup(c, 'loose', 2, true, true);
    const first = run({ ...job, reach: true, horizon: 2 * c.maxiter }, 'simd');
    let inPhase = 0;
    for (let p = 0; p < pixels; p++) if (first.checkpoints[p * CHECKPOINT] === 3) inPhase++;
    expect(inPhase).toBeGreaterThan(0);
    // a raised limit resumes pixels from those checkpoints, paired as one at a time
    const raised = { ...job, maxiter: 4500, reach: true, horizon: 2 * c.maxiter, resume: first.checkpoints };
    expect(expectPairsAlike(raised).r.resumed).toBeGreaterThan(0);
  });
});

describe('interior checks in the direct phase (attracting cycles)', () => {
  // the seahorse valley at 4.6e-6: a period-39 minibrot and its satellites take much of the view, and the
  // pixels beside the reference orbit stay in deltas throughout
  const c: CaseView = {
    fractal: 'mandelbrot',
    center: SEAHORSE,
    scale: '4.6e-6',
    width: 40,
    height: 24,
    maxiter: 20_000,
    bailout: 2,
  };
  const n = c.width * c.height;
  const run = (job: RowsJob) => runRange(job, 'simd');
  const base = { ...setup(c, 'loose', 2, true, true).job, reach: true, horizon: 2 * c.maxiter };

  it('end bounded pixels early, with the channels of iterating them to the limit', () => {
    const plain = run(base);
    const checked = run({ ...base, interior: true });
    let bounded = 0;
    for (let p = 0; p < n; p++) {
      if (plain.out[4 * p]! < 0) bounded++;
      // count, class and smooth count as the full iteration gives them; the trap from the cycle's points
      expect(checked.out.subarray(4 * p, 4 * p + 3), `pixel ${p}`).toEqual(
        plain.out.subarray(4 * p, 4 * p + 3),
      );
      expect(checked.out[4 * p + 3]).toBeCloseTo(plain.out[4 * p + 3]!, 3);
    }
    expect(bounded).toBeGreaterThan(n / 8);
    expect(plain.r.proven).toBe(0);
    // checked in either phase, deltas and direct
    expect(checked.r.proven).toBeGreaterThan(0.97 * bounded);
    expect(checked.r.steps).toBeLessThan(plain.r.steps / 4);
    // a proven pixel differs at no higher limit (its reach the float32 cap); one still running differs at any
    let proven = 0;
    for (let p = 0; p < n; p++) {
      if (checked.out[4 * p]! >= 0) continue;
      expect([2 ** 24, c.maxiter]).toContain(checked.reach[p]);
      if (checked.reach[p] === 2 ** 24 && checked.out[4 * p + 1]! < 2) proven++;
    }
    expect(proven).toBe(checked.r.proven);
  });

  it('check alike one pixel at a time and in pairs', () => {
    const single = expectPairsAlike({ ...base, interior: true });
    expect(single.r.proven).toBeGreaterThan(0);
  });

  it('a raised limit resumed from checkpoints ends every pixel as a frame computed at it', () => {
    const low = { ...base, interior: true, maxiter: 3000, horizon: 2 * 3000 };
    const first = run(low);
    const resumed = run({ ...low, maxiter: 6000, horizon: 12_000, resume: first.checkpoints });
    const fresh = run({ ...low, maxiter: 6000, horizon: 12_000 });
    expect(resumed.r.resumed).toBeGreaterThan(0);
    expect(resumed.out).toEqual(fresh.out);
    expect(resumed.r.proven).toBe(fresh.r.proven);
  });
});

describe('quadratic skips (z² + c past the linear radius)', () => {
  const target = seahorseTarget(32, 18);
  // as for the direct phase: unstable pixels may differ between two counts each within β of the pixel
  for (const [name, c, fewer, agree] of [
    ['target 1e-12', target, 0.7, 0.9],
    ['seahorse 1e-14', small('pub-seahorse-1e-14', 32, 18), 0.8, 0.8],
    ['cusp 1e-14', small('pub-cusp-1e-14', 32, 18), 0.5, 0.9],
    ['Julia', small('pub-julia', 32, 18), 1, 0.9],
  ] as const) {
    it(`${name}: fewer loop steps than the linear table, counts as perturbation to the end gives them up to β`, () => {
      const quad = render(c, true, true);
      const linear = render(c, true);
      const plain = render(c, false);
      expect(quad.r.steps).toBeLessThanOrEqual(linear.r.steps * fewer);
      expect(quad.r.flagged).toBe(0);
      // the bound counts in β, and stays within the linear table's error
      expect(quad.r.backwardMax).toBeLessThan(Math.max(2 * linear.r.backwardMax, 1e-6));
      expectAgrees(c, quad.out, plain.out, agree);
    });
  }
});

describe('known exact counts through double-delta rows', () => {
  // OEIS A097486: c = −0.75 + 10^−k i escapes after these many iterations; pixel (0, 0) of a 1×2 image of
  // height 4·10^−k centered at −0.75 is that point (its pixels are 2·10^−k, its center half a pixel up)
  const A097486 = [3, 33, 315, 3143, 31417, 314160];
  A097486.forEach((count, k) => {
    it(`−0.75 + 1e-${k} i escapes at ${count}`, () => {
      const c: CaseView = {
        fractal: 'mandelbrot',
        center: ['-0.75', '0'],
        scale: `4e-${k}`,
        width: 1,
        height: 2,
        maxiter: 400_000,
        bailout: 2,
      };
      const { job } = setup(c, 'loose');
      const out = new Float32Array(2 * 4);
      const r = perturbRows(job, 0, 2, out);
      expect(out[0]).toBe(count);
      expect(out[1]).toBe(0);
      expect(r.flagged).toBe(0);
    });
  });
});

describe('the row pool', () => {
  const c = small('pub-m41-1e-50', 40, 30);
  it('renders the image in batches (inline without Worker) exactly as one call does', async () => {
    const { job } = setup(c, 'loose');
    const whole = new Float32Array(c.width * c.height * 4);
    perturbRows(job, 0, c.height, whole);
    const progress: number[] = [];
    const pooled = await renderRows(job, { onProgress: (done) => progress.push(done) });
    expect(pooled.pixels).toEqual(whole);
    expect(progress.at(-1)).toBe(c.width * c.height);
    expect(pooled.workers).toBe(0);
  });
  it('stops on an aborted signal with an AbortError', async () => {
    const { job } = setup({ ...c, width: 128, height: 64 }, 'loose');
    const controller = new AbortController();
    const pending = renderRows(job, { signal: controller.signal, onProgress: () => controller.abort() });
    await expect(pending).rejects.toThrow('render cancelled');
    // the next render is not held up by the cancelled one
    await expect(renderRows(job)).resolves.toHaveProperty('pixels');
  });
});

/** A parameter-plane view (z^power + c): its orbit, pixel geometry, parameters and deep plan. */
function deepCase(c: CaseView, mode: 'perturbation' | 'perturbation-f64', power = 2) {
  const { view, geometry: g, orbit, params } = caseOrbit(c, 0, power);
  const plan = deepPlan(
    { plane: 'parameter', power, iterations: c.maxiter, bailout: c.bailout },
    { ...view },
    mode,
  );
  return { view, orbit, g, params, plan };
}

/** A Mandelbrot reference view at another size (`deepCase`). */
function resizedCase(id: string, width: number, height: number, mode: 'perturbation' | 'perturbation-f64') {
  return deepCase({ ...referenceCase(id), width, height }, mode);
}

describe('correctWithDoubles (the GPU pass’s correction)', () => {
  it('recomputes the pixels a float32 pass flagged with double deltas and clears their marks', async () => {
    const { view, orbit, g, params, plan } = resizedCase('pub-m41-1e-50', 24, 14, 'perturbation');
    // the GPU pass's tables of the view, which the correction reuses
    const main = buildBla(orbit.main, true, maxOffsetLog2(24, 14, g), 2);
    // a stand-in for the GPU's channels: garbage counts on the flagged pixels
    const raw = new Float32Array(24 * 14 * 4);
    const flagged = [0, 25, 200, 335];
    for (const p of flagged) raw.set([12345, 2, 12345, 0], 4 * p);
    const r = await correctWithDoubles(raw, view, plan, orbit, false, { main, rebase: main });
    expect(r.corrected).toBe(flagged.length);
    for (const p of flagged) {
      const m = perturbPixel(orbit, params, pixelOffset(view, g, p % 24, Math.floor(p / 24)), 'f64');
      expect(raw[4 * p]).toBe(m.count);
      expect(raw[4 * p + 1]).toBe(m.cls);
    }
    expect(raw[4 * 1]).toBe(0); // untouched
  });
});

describe('doubleDeltaChannels', () => {
  it('gives every stable sample of pub-seahorse-1e-14 at 64×36 the count of its own pixel', async () => {
    const { view, orbit, g, params, plan } = resizedCase('pub-seahorse-1e-14', 64, 36, 'perturbation-f64');
    expect(plan.deltas).toBe('double');
    const result = await doubleDeltaChannels(view, plan, orbit, false);
    let same = 0;
    for (let k = 0; k < 64 * 36; k += 37) {
      const i = k % 64;
      const j = Math.floor(k / 64);
      const m = perturbPixel(orbit, params, pixelOffset(view, g, i, j), 'f64');
      if (m.count === result.pixels[k * 4]) same++;
    }
    // the loose radii and the direct phase move a few boundary pixels by their backward error (< 1/64 px);
    // most agree exactly
    expect(same / Math.ceil((64 * 36) / 37)).toBeGreaterThan(0.85);
    expect(result.backwardMax).toBeLessThan(BACKWARD_LIMIT);
    expect(result.blaLevels).toBeGreaterThan(0);
    expect(result.pixels.some((v) => Number.isNaN(v))).toBe(false);
  });
});

describe('a multibrot (power 3) deep view', () => {
  it('gets its own BLA table (A = 3Z²), and renders with it the counts of step-by-step iteration', async () => {
    const c: CaseView = {
      fractal: 'mandelbrot',
      center: ['0.3', '0.69035550507008536'],
      scale: '1e-10',
      width: 24,
      height: 14,
      maxiter: 2000,
      bailout: 2,
    };
    const { view, g, orbit, params, plan } = deepCase(c, 'perturbation-f64', 3);
    expect(buildBla(orbit.main, true, -30, 3).levels).toBeGreaterThan(0);
    const result = await doubleDeltaChannels(view, plan, orbit, false);
    expect(result.blaLevels).toBeGreaterThan(0);
    expect(result.pixels.some((v) => Number.isNaN(v))).toBe(false);
    for (const [i, j] of [
      [0, 0],
      [23, 13],
      [11, 6],
    ] as const) {
      const m = perturbPixel(orbit, params, pixelOffset(view, g, i, j), 'f64');
      expect(result.pixels[(j * view.width + i) * 4]).toBe(m.count);
    }
  });
});
