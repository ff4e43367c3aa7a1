/**
 * `npx tsx bench/deepRaise.ts [--size 160x90] [--rounds 3] [--under 2]`: what raising a deep frame's limit
 * from its own pixels costs (`DeepOptions.raiseLimit`, double deltas on the CPU, inline in Node). Each
 * seahorse view starts at the limit auto resolved for it divided by `under` (a probe that under-chose) and raises with the scene's own raise
 * (`scene/limitRaise.ts`); against it, in the same run and alternating: the frame at the final limit
 * computed once, and the raise computed without reuse (every limit's frame whole, as a restart does). The
 * raised counts are checked against the single frame's. Then formula views the same way (map frames, which
 * continue where the raised limit's references are the frame's). Prints a table; it writes no results
 * section.
 */
import { parseDocument } from '../src/document/document.ts';
import { deepChannels, type DeltaPasses } from '../src/precision/pipeline/deepFrame.ts';
import { deepLimitRaise } from '../src/renderers/deepRaise.ts';
import { limitRaiser } from '../src/scene/limitRaise.ts';
import { keyframeScene, type SceneSpec } from '../src/scene/sceneSpec.ts';
import { resolveLimit } from '../src/scene/resolveLimit.ts';
import { formulaCase } from '../tests/support/formulaCases.ts';
import { SEAHORSE } from '../tests/support/referenceCases.ts';
import { median } from './stats.ts';

const device = { softwareGl: true, renderer: 'bench' };
const noGpu: DeltaPasses = {
  backend: 'none',
  iterate: () => Promise.reject(new Error('double deltas ran GPU passes')),
};

function flag(name: string): string | undefined {
  const k = process.argv.indexOf(`--${name}`);
  return k >= 0 ? process.argv[k + 1] : undefined;
}

const [width, height] = (flag('size') ?? '160x90').split('x').map(Number) as [number, number];
const rounds = Number(flag('rounds') ?? 3);
const under = Number(flag('under') ?? 2);
const size = { width, height };

/** A frame of another view: nothing of the last frame or its reference serves the next one. */
async function elsewhere(): Promise<void> {
  const plan = { plane: 'parameter', power: 2, center: ['0.3', '0.5'], scale: '1e-3', rotation: 0 } as const;
  const far = { ...plan, maxiter: 100, bailout: 2, deltas: 'double', correction: 'pool' } as const;
  await deepChannels({ plan: far, width: 8, height: 8, keepTrap: false }, noGpu);
}

async function timed<T>(run: () => Promise<T>): Promise<{ ms: number; value: T }> {
  await elsewhere();
  const start = performance.now();
  const value = await run();
  return { ms: performance.now() - start, value };
}

/** The seahorse views, and formula views (map frames) of the formula reference. */
const views: { readonly name: string; readonly keyframe: Record<string, unknown> }[] = [
  ...['1e-12', '1e-20', '1e-30'].map((scale) => ({
    name: scale,
    keyframe: { render: { method: 'complexPlot', center: SEAHORSE, scale } },
  })),
  ...['ship-1e-12', 'hybrid-1e-20', 'ship-1e-40'].map((id) => {
    const c = formulaCase(id);
    return {
      name: id,
      keyframe: {
        fractal: { type: 'formula', formula: c.formula, iterations: 'auto', bailout: c.bailout },
        render: { method: 'complexPlot', center: c.center, scale: c.scale },
      },
    };
  }),
];

const rows: string[] = [];
for (const { name: scale, keyframe: view } of views) {
  const parsed = parseDocument({ keyframes: [view] });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  const keyframe = parsed.doc.keyframes[0]!;
  const auto = await resolveLimit(keyframe, size);
  if (!auto) throw new Error(`no auto limit at ${scale}`);
  const start = { ...auto, iterations: Math.round(auto.iterations / under) };
  const specAt = (limit: typeof auto): SceneSpec => keyframeScene(keyframe, size, device, undefined, limit);
  const spec = specAt(start);
  const frame = { plan: spec.deep!, ...size, keepTrap: false };
  const raised = () => {
    const seam = deepLimitRaise(spec, limitRaiser(specAt), () => noGpu);
    return deepChannels(frame, noGpu, seam.options);
  };
  const first = await raised();
  const limits: number[] = [];
  for (let l = frame.plan.maxiter; l <= first.plan.maxiter; l *= 2) limits.push(l);
  const times = { raise: [] as number[], single: [] as number[], restart: [] as number[] };
  let reiterated = 0;
  let resumed = 0;
  for (let round = 0; round < rounds; round++) {
    const r = await timed(raised);
    times.raise.push(r.ms);
    reiterated = r.value.stats.reiterated ?? 0;
    resumed = r.value.stats.resumed ?? 0;
    const s = await timed(() => deepChannels({ ...frame, plan: first.plan }, noGpu));
    times.single.push(s.ms);
    const counts = (p: Float32Array) => p.filter((_, k) => k % 4 === 0);
    if (counts(r.value.pixels).some((c, k) => c !== counts(s.value.pixels)[k]))
      throw new Error(`raised counts differ from the single frame's at ${scale}`);
    const restart = await timed(async () => {
      for (const l of limits) {
        await elsewhere();
        await deepChannels({ ...frame, plan: { ...frame.plan, maxiter: l } }, noGpu);
      }
    });
    times.restart.push(restart.ms);
  }
  const [raise, single, restart] = [median(times.raise), median(times.single), median(times.restart)];
  rows.push(
    `| ${scale} | ${frame.plan.maxiter} | ${limits.join(' → ')} | ${first.census.atLimit} | ${reiterated} (${resumed}) | ` +
      `${raise.toFixed(0)} | ${single.toFixed(0)} | ${restart.toFixed(0)} | ${(raise / single).toFixed(2)} |`,
  );
}
console.log(
  `${width}×${height}, start at auto / ${under}, ${rounds} rounds, medians (ms), double deltas and maps inline in Node`,
);
console.log(
  '| view | start limit | limits | at final limit | pixels iterated again (resumed) | raise | single at final | restart | raise / single |',
);
console.log('|---|---|---|---|---|---|---|---|---|');
for (const row of rows) console.log(row);
