import { describe, expect, it } from 'vitest';
import { buildBla } from '../../../src/precision/bla/linearBla.ts';
import { rowsOrbits } from '../../../src/precision/bla/plain.ts';
import { BLA_MIN_LEVEL } from '../../../src/precision/pipeline/limits.ts';
import { maxOffsetLog2 } from '../../../src/precision/pipeline/view.ts';
import { binomials } from '../../../src/precision/kernels/pixelMirror.ts';
import { caseOrbit } from '../../support/referenceCases.ts';
import { multibrotCase } from '../../support/multibrotCases.ts';
import { seededRandom } from '../../support/random.ts';

type C = readonly [number, number];
const mul = (a: C, b: C): C => [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]];
const abs = (a: C) => Math.hypot(a[0], a[1]);

/** One exact perturbation step of z^p + c in doubles: (Z + δ)^p − Z^p + δc, by the binomial expansion. */
function exactStep(Z: C, d: C, dc: C, p: number): C {
  const coef = binomials(p);
  // Σ_{k≥1} C(p,k)·Z^(p−k)·δ^k by Horner in δ
  let acc: C = [1, 0];
  for (let k = p - 1; k >= 1; k--) {
    let zp: C = [coef[k]!, 0];
    for (let n = 0; n < p - k; n++) zp = mul(zp, Z);
    const t = mul(d, acc);
    acc = [zp[0] + t[0], zp[1] + t[1]];
  }
  const s = mul(d, acc);
  return [s[0] + dc[0], s[1] + dc[1]];
}

/** A deep multibrot case's orbit (plain doubles) and table, at the case's own image size. */
function tableOf(id: string) {
  const c = multibrotCase(id);
  const { geometry: g, orbit } = caseOrbit(c, 0, c.power);
  const logMaxDc = maxOffsetLog2(c.width, c.height, g);
  return { c, logMaxDc, bla: buildBla(orbit.main, true, logMaxDc, c.power), plain: rowsOrbits(orbit).main };
}

describe('BLA of the multibrots (z^p + c, p ≥ 3)', () => {
  for (const id of ['multibrot3-1e-20', 'multibrot4-1e-30']) {
    it(`${id}: a skip from inside its float32 radius errs by no more than the steps it replaces drop`, () => {
      const { c, logMaxDc, bla, plain } = tableOf(id);
      const p = c.power;
      const eps = 2 ** -24;
      expect(bla.levels).toBeGreaterThan(5);
      const next = seededRandom(7);
      let tested = 0;
      let worst = 0;
      for (let k = 0; k < bla.levels; k++) {
        const l = 2 ** (BLA_MIN_LEVEL + k);
        for (let n = 0; n < 12; n++) {
          const j = Math.floor(next() * bla.count[k]!);
          const q = bla.offset[k]! + j;
          if (!(bla.logR32[q]! > -1000)) continue;
          const unit = (): C => {
            const a = 2 * Math.PI * next();
            return [Math.cos(a), Math.sin(a)];
          };
          const r = 0.99 * 2 ** bla.logR32[q]!;
          const u = unit();
          const v = unit();
          const d0: C = [r * u[0], r * u[1]];
          const dc: C = [2 ** logMaxDc * v[0], 2 ** logMaxDc * v[1]];
          // the exact l steps, and the first-order bound on what dropping δ^2.. at each step costs:
          // e ← |A_n|·e + (ε/2)·|A_n·δ_n|, the relative error every entry's radius allows a step
          let d = d0;
          let e = 0;
          const s = 1 + j * l;
          for (let m = s; m < s + l; m++) {
            const Z: C = [plain.x[m]!, plain.y[m]!];
            let a: C = [p, 0];
            for (let t = 1; t < p; t++) a = mul(a, Z);
            const linear = mul(a, d);
            e = abs(a) * e + (eps / 2) * abs(linear);
            const exact = exactStep(Z, d, dc, p);
            // what this step drops, against the ε/2 of its linear term the radius promises
            const dropped = abs([exact[0] - linear[0] - dc[0], exact[1] - linear[1] - dc[1]]);
            const share = dropped / ((eps / 2) * abs(linear));
            expect(share, `level ${k} entry ${j}, step ${m - s}`).toBeLessThanOrEqual(1 + 1e-6);
            worst = Math.max(worst, share);
            d = exact;
          }
          const A: C = [bla.ax[q]! * 2 ** bla.ae[q]!, bla.ay[q]! * 2 ** bla.ae[q]!];
          const B: C = [bla.bx[q]! * 2 ** bla.be[q]!, bla.by[q]! * 2 ** bla.be[q]!];
          const ad = mul(A, d0);
          const bc = mul(B, dc);
          const err = abs([ad[0] + bc[0] - d[0], ad[1] + bc[1] - d[1]]);
          // the bound plus the doubles' own roundings (l steps of a few u each)
          expect(err, `level ${k} entry ${j}`).toBeLessThanOrEqual(1.01 * e + 8 * l * 2 ** -53 * abs(d));
          tested++;
        }
      }
      expect(tested).toBeGreaterThan(40);
      // the radius is about as large as the bound lets it be: some step uses most of its allowance
      expect(worst).toBeGreaterThan(0.5);
    });
  }

  it('entries linearize z^p + c: A of a skip is the product of p·Z^(p−1) over its steps', () => {
    const { bla, plain, c } = tableOf('multibrot3-1e-30');
    const l = 2 ** BLA_MIN_LEVEL;
    for (const j of [0, 1, 17, 100]) {
      let a: C = [1, 0];
      for (let m = 1 + j * l; m < 1 + (j + 1) * l; m++) {
        const Z: C = [plain.x[m]!, plain.y[m]!];
        a = mul(mul(mul([c.power, 0], Z), Z), a);
      }
      const q = bla.offset[0]! + j;
      const A: C = [bla.ax[q]! * 2 ** bla.ae[q]!, bla.ay[q]! * 2 ** bla.ae[q]!];
      expect(abs([A[0] - a[0], A[1] - a[1]])).toBeLessThan(1e-12 * abs(a));
    }
  });
});
