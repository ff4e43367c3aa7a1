/**
 * `npm run bench:accuracy`: error against run time for every precision mode that can represent each view.
 * Cases: `../shared/reference/escape-reference.json` (MPFR counts) plus exact counts of our own (OEIS A097486,
 * c = 1/4 + 1e-12, the Misiurewicz self-similarity at c = i). Writes `bench/accuracy.md` and `bench/accuracy.svg`.
 *
 * Modes run on the CPU here (Node has no GPU): `f32` and `perturbation` are operation-by-operation float32
 * mirrors of the GPU programs (Math.fround), so their error is the GPU algorithm's; times are CPU times for
 * the evaluated samples, which rank the modes but are not GPU frame times.
 */
import { writeFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { decimalToFloatExp } from '../src/precision/bigFixed.ts';
import { pixelGeometry, pixelOffset, type DeepView } from '../src/precision/deepView.ts';
import { offsetOf, perturbPixel, type PixelOffset } from '../src/precision/perturb.ts';
import { referenceOrbit, type ReferenceOrbit } from '../src/precision/referenceOrbit.ts';
import {
  referenceCases,
  type ReferenceCase as Case,
  type ReferenceSample as Sample,
} from '../tests/referenceCases.ts';

type Mode = 'f32' | 'f64' | 'perturbation' | 'perturbation-f64';
const MODES: readonly Mode[] = ['f32', 'f64', 'perturbation', 'perturbation-f64'];

interface Row {
  case: string;
  mode: Mode;
  stable: number;
  mismatch: number;
  within1: number;
  flips: number;
  meanAbs: number;
  corrected: number;
  referenceMs: number;
  ms: number;
}

const cases = referenceCases();

/** float32 mirror of `fractal/mandelbrot.glsl` / `fractal/julia.glsl` with `method/complexPlot.glsl`. */
function f32Count(c: Case, s: Sample): number {
  const f = Math.fround;
  const px = f(Number(c.scale) / c.height);
  const u = f(f(s.i + 0.5 - c.width / 2) * px);
  const v = f(f(c.height / 2 - s.j - 0.5) * px);
  const r = c.rotation ?? 0;
  const cr = f(Math.cos(r));
  const sr = f(Math.sin(r));
  const x0 = f(f(Number(c.center[0])) + f(f(u * cr) - f(v * sr)));
  const y0 = f(f(Number(c.center[1])) + f(f(u * sr) + f(v * cr)));
  return iterate(c, x0, y0, f);
}

function f64Count(c: Case, s: Sample): number {
  const px = Number(c.scale) / c.height;
  const u = (s.i + 0.5 - c.width / 2) * px;
  const v = (c.height / 2 - s.j - 0.5) * px;
  const r = c.rotation ?? 0;
  const x0 = Number(c.center[0]) + (u * Math.cos(r) - v * Math.sin(r));
  const y0 = Number(c.center[1]) + (u * Math.sin(r) + v * Math.cos(r));
  return iterate(c, x0, y0, (x) => x);
}

/** Direct iteration with exact-repeat periodicity, as the GPU chunks do. */
function iterate(c: Case, px: number, py: number, f: (x: number) => number): number {
  const b2 = f(c.bailout * c.bailout);
  const julia = c.fractal === 'julia';
  const cx = julia ? f(Number(c.c![0])) : px;
  const cy = julia ? f(Number(c.c![1])) : py;
  let x = julia ? px : 0;
  let y = julia ? py : 0;
  if (julia && f(f(x * x) + f(y * y)) > b2) return 0;
  let sx = x;
  let sy = y;
  let since = 0;
  let window = 8;
  for (let n = 1; n <= c.maxiter; n++) {
    const nx = f(f(f(x * x) - f(y * y)) + cx);
    y = f(f(2 * f(x * y)) + cy);
    x = nx;
    if (f(f(x * x) + f(y * y)) > b2) return n;
    if (x === sx && y === sy) break;
    if (++since === window) {
      sx = x;
      sy = y;
      since = 0;
      window *= 2;
    }
  }
  return -1;
}

function orbitFor(c: Case, view: DeepView): ReferenceOrbit {
  const g = pixelGeometry(view);
  return referenceOrbit({
    fractal: c.fractal,
    power: 2,
    center: c.center,
    ...(c.c ? { c: [Number(c.c[0]), Number(c.c[1])] as const } : {}),
    maxiter: c.maxiter,
    bailout: c.bailout,
    bits: g.bits,
  });
}

function run(c: Case, mode: Mode): Row {
  const view: DeepView = {
    center: c.center,
    scale: c.scale,
    rotation: c.rotation ?? 0,
    width: c.width,
    height: c.height,
  };
  const g = pixelGeometry(view);
  const start = performance.now();
  const orbit = mode.startsWith('perturbation') ? orbitFor(c, view) : undefined;
  const referenceMs = performance.now() - start;
  const params = { fractal: c.fractal, power: 2, maxiter: c.maxiter, bailout: c.bailout };
  let stable = 0;
  let mismatch = 0;
  let within1 = 0;
  let flips = 0;
  let absSum = 0;
  let escapedBoth = 0;
  let corrected = 0;
  for (const s of c.samples) {
    let count: number;
    if (mode === 'f32') count = f32Count(c, s);
    else if (mode === 'f64') count = f64Count(c, s);
    else {
      const dc = pixelOffset(view, g, s.i, s.j);
      const r = perturbPixel(orbit!, params, dc, mode === 'perturbation' ? 'f32' : 'f64');
      count = r.count;
      if (mode === 'perturbation' && r.unreliable) {
        // the renderer's correction pass: recompute with double deltas
        corrected++;
        count = perturbPixel(orbit!, params, dc, 'f64').count;
      }
    }
    if (!s.stable) continue;
    stable++;
    if (count !== s.count) mismatch++;
    if (count < 0 !== s.count < 0) flips++;
    else {
      if (Math.abs(count - s.count) <= 1) within1++;
      if (count >= 0) {
        absSum += Math.abs(count - s.count);
        escapedBoth++;
      }
    }
  }
  return {
    case: c.id,
    mode,
    stable,
    mismatch: mismatch / stable,
    within1: within1 / stable,
    flips,
    meanAbs: escapedBoth ? absSum / escapedBoth : 0,
    corrected: corrected / c.samples.length,
    referenceMs,
    ms: performance.now() - start,
  };
}

/** Exact counts of our own: one point each, perturbed from a nearby exact reference. */
function extraChecks(): string[] {
  const lines: string[] = [];
  const mandel = (maxiter: number) => ({ fractal: 'mandelbrot' as const, power: 2, maxiter, bailout: 2 });
  const im = (text: string): PixelOffset => {
    const d = decimalToFloatExp(text);
    return offsetOf(0, d.mant, d.exp);
  };
  const re = (text: string): PixelOffset => {
    const d = decimalToFloatExp(text);
    return offsetOf(d.mant, 0, d.exp);
  };
  const direct = (cx: number, cy: number, maxiter: number): number => {
    let x = 0;
    let y = 0;
    for (let n = 1; n <= maxiter; n++) {
      [x, y] = [x * x - y * y + cx, 2 * x * y + cy];
      if (x * x + y * y > 4) return n;
    }
    return -1;
  };
  lines.push(
    '| check | exact | double direct | perturbation f32 deltas | perturbation f64 deltas | time (f32 / f64) |',
  );
  lines.push('| --- | ---: | ---: | ---: | ---: | ---: |');
  const A097486 = [3, 33, 315, 3143, 31417, 314160, 3141593];
  const t0 = performance.now();
  const ref = referenceOrbit({
    fractal: 'mandelbrot',
    power: 2,
    center: ['-0.75', '0'],
    maxiter: 3_200_000,
    bailout: 2,
    bits: 96,
  });
  const refMs = performance.now() - t0;
  A097486.forEach((exact, k) => {
    const a = performance.now();
    const p32 = perturbPixel(ref, mandel(3_200_000), im(`1e-${k}`), 'f32').count;
    const b = performance.now();
    const p64 = perturbPixel(ref, mandel(3_200_000), im(`1e-${k}`), 'f64').count;
    const e = performance.now();
    lines.push(
      `| A097486 −0.75 + 1e-${k} i | ${exact} | ${direct(-0.75, 10 ** -k, 3_200_000)} | ${p32} | ${p64} | ${(b - a).toFixed(0)} / ${(e - b).toFixed(0)} ms |`,
    );
  });
  const t1 = performance.now();
  const cusp = referenceOrbit({
    fractal: 'mandelbrot',
    power: 2,
    center: ['0.25', '0'],
    maxiter: 3_200_000,
    bailout: 2,
    bits: 96,
  });
  const cuspMs = performance.now() - t1;
  {
    const a = performance.now();
    const p32 = perturbPixel(cusp, mandel(3_200_000), re('1e-12'), 'f32').count;
    const b = performance.now();
    const p64 = perturbPixel(cusp, mandel(3_200_000), re('1e-12'), 'f64').count;
    const e = performance.now();
    lines.push(
      `| c = 1/4 + 1e-12 | 3141591 | ${direct(0.25 + 1e-12, 0, 3_200_000)} | ${p32} | ${p64} | ${(b - a).toFixed(0)} / ${(e - b).toFixed(0)} ms |`,
    );
  }
  lines.push('');
  lines.push(
    `Reference orbits (BigInt, 96 bits, 3.2e6 iterations): −0.75 in ${refMs.toFixed(0)} ms, 1/4 in ${cuspMs.toFixed(0)} ms.`,
  );
  // Misiurewicz c = i: ρ = 4(1 + i), ρ⁸ = 2^20, so n(i + δ·2^-20j) = n(i + δ) + 16j at every depth
  const mis = referenceOrbit({
    fractal: 'mandelbrot',
    power: 2,
    center: ['0', '1'],
    maxiter: 10000,
    bailout: 2,
    bits: 64,
  });
  const d = offsetOf(0.37, 0.21, -12);
  const base = perturbPixel(mis, mandel(10000), d, 'f64').count;
  let ok32 = 0;
  let ok64 = 0;
  let total = 0;
  for (let j = 1; j <= 500; j++) {
    total++;
    const dj = { ...d, e: d.e - 20 * j };
    if (perturbPixel(mis, mandel(10000), dj, 'f32').count === base + 16 * j) ok32++;
    if (perturbPixel(mis, mandel(10000), dj, 'f64').count === base + 16 * j) ok64++;
  }
  lines.push(
    `Misiurewicz c = i, n(i + δ·2^−20j) = n(i + δ) + 16j for j = 1…500 (depth down to 1e−${Math.round(500 * 20 * Math.log10(2) + 12 * Math.log10(2))}): ` +
      `float32 deltas ${ok32}/${total}, double deltas ${ok64}/${total}.`,
  );
  return lines;
}

function pct(x: number): string {
  return `${(100 * x).toFixed(1)} %`;
}

function svg(rows: Row[]): string {
  const W = 760;
  const H = 460;
  const L = 70;
  const B = 50;
  const T = 30;
  const R = 190;
  const floor = 1e-3;
  const xs = rows.map((r) => Math.max(r.ms, 0.1));
  const x0 = Math.floor(Math.log10(Math.min(...xs)));
  const x1 = Math.ceil(Math.log10(Math.max(...xs)));
  const y0 = Math.log10(floor);
  const y1 = 0;
  const px = (ms: number) => L + ((Math.log10(Math.max(ms, 0.1)) - x0) / (x1 - x0)) * (W - L - R);
  const py = (err: number) => T + ((y1 - Math.log10(Math.max(err, floor))) / (y1 - y0)) * (H - T - B);
  const colors: Record<Mode, string> = {
    f32: '#d62728',
    f64: '#ff7f0e',
    perturbation: '#1f77b4',
    'perturbation-f64': '#2ca02c',
  };
  const shapes = ['circle', 'square', 'diamond', 'triangle', 'cross', 'star', 'hex'];
  const caseIds = [...new Set(rows.map((r) => r.case))];
  const marker = (shape: string, x: number, y: number, color: string): string => {
    const s = 5;
    switch (shape) {
      case 'square':
        return `<rect x="${x - s}" y="${y - s}" width="${2 * s}" height="${2 * s}" fill="${color}"/>`;
      case 'diamond':
        return `<polygon points="${x},${y - s - 1} ${x + s + 1},${y} ${x},${y + s + 1} ${x - s - 1},${y}" fill="${color}"/>`;
      case 'triangle':
        return `<polygon points="${x},${y - s - 1} ${x + s + 1},${y + s} ${x - s - 1},${y + s}" fill="${color}"/>`;
      case 'cross':
        return `<path d="M${x - s} ${y - s}L${x + s} ${y + s}M${x - s} ${y + s}L${x + s} ${y - s}" stroke="${color}" stroke-width="2.5"/>`;
      default:
        return `<circle cx="${x}" cy="${y}" r="${s}" fill="${color}"/>`;
    }
  };
  const parts: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" font-family="sans-serif" font-size="12">`,
    `<rect width="${W}" height="${H}" fill="white"/>`,
    `<text x="${L}" y="18" font-size="14">Mismatch rate on stable samples vs CPU time (log axes; 0 plotted at ${floor})</text>`,
  ];
  for (let k = x0; k <= x1; k++) {
    const x = px(10 ** k);
    parts.push(`<line x1="${x}" y1="${T}" x2="${x}" y2="${H - B}" stroke="#ddd"/>`);
    parts.push(
      `<text x="${x}" y="${H - B + 16}" text-anchor="middle">${10 ** k >= 1000 ? `${10 ** (k - 3)} s` : `${10 ** k} ms`}</text>`,
    );
  }
  for (let k = y0; k <= y1; k++) {
    const y = py(10 ** k);
    parts.push(`<line x1="${L}" y1="${y}" x2="${W - R}" y2="${y}" stroke="#ddd"/>`);
    parts.push(
      `<text x="${L - 6}" y="${y + 4}" text-anchor="end">${k === y0 ? '≤0.1 %' : `${10 ** (k + 2)} %`}</text>`,
    );
  }
  parts.push(
    `<text x="${(L + W - R) / 2}" y="${H - 12}" text-anchor="middle">time for the case's samples (reference orbit included)</text>`,
  );
  for (const r of rows) {
    parts.push(
      marker(shapes[caseIds.indexOf(r.case) % shapes.length]!, px(r.ms), py(r.mismatch), colors[r.mode]),
    );
  }
  let ly = T + 10;
  for (const mode of MODES) {
    parts.push(
      `<circle cx="${W - R + 20}" cy="${ly}" r="5" fill="${colors[mode]}"/><text x="${W - R + 32}" y="${ly + 4}">${mode}</text>`,
    );
    ly += 18;
  }
  ly += 10;
  caseIds.forEach((id, k) => {
    parts.push(marker(shapes[k % shapes.length]!, W - R + 20, ly, '#555'));
    parts.push(`<text x="${W - R + 32}" y="${ly + 4}">${id}</text>`);
    ly += 18;
  });
  parts.push('</svg>');
  return parts.join('\n') + '\n';
}

function main(): void {
  const rows: Row[] = [];
  for (const c of cases) {
    for (const mode of MODES) {
      const row = run(c, mode);
      rows.push(row);
      console.log(
        `${c.id.padEnd(20)} ${mode.padEnd(17)} mismatch ${pct(row.mismatch).padStart(7)}  ${row.ms.toFixed(0)} ms`,
      );
    }
  }
  const md: string[] = [
    '# Accuracy against run time',
    '',
    'Generated by `npm run bench:accuracy` (bench/accuracy.ts). Counts are compared with the MPFR reference',
    '(`../shared/reference/escape-reference.json`, 200 samples a case) on the stable samples.',
    '',
    '- `f32`: the float32 GPU program, mirrored on the CPU operation by operation (Math.fround).',
    '- `f64`: direct double-precision iteration (CPU only; WebGL2 has no doubles).',
    '- `perturbation`: the GPU algorithm: BigInt reference orbit, float32 deltas with an extended exponent,',
    '  Zhuoran rebasing; pixels it marks unreliable are recomputed with double deltas (corrected rate).',
    '- `perturbation-f64`: the same with double deltas everywhere (the accurate reference mode).',
    '',
    "Times are CPU milliseconds in Node for the case's samples, reference orbit included: they rank the modes",
    'and show the orbit cost; they are not GPU frame times.',
    '',
    '| case | mode | stable | mismatch | within ±1 | in/out flips | mean \\|Δcount\\| | corrected | orbit ms | ms |',
    '| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |',
    ...rows.map(
      (r) =>
        `| ${r.case} | ${r.mode} | ${r.stable} | ${pct(r.mismatch)} | ${pct(r.within1)} | ${r.flips} | ${r.meanAbs.toFixed(2)} | ` +
        `${r.mode === 'perturbation' ? pct(r.corrected) : '–'} | ${r.mode.startsWith('perturbation') ? r.referenceMs.toFixed(1) : '–'} | ${r.ms.toFixed(0)} |`,
    ),
    '',
    '## Exact counts of our own',
    '',
    ...extraChecks(),
    '',
    '![error against time](accuracy.svg)',
    '',
  ];
  writeFileSync(resolve(import.meta.dirname, 'accuracy.md'), md.join('\n'));
  writeFileSync(resolve(import.meta.dirname, 'accuracy.svg'), svg(rows));
  console.log('wrote bench/accuracy.md and bench/accuracy.svg');
}

main();
