/**
 * `npx tsx bench/gpuRaise.ts [--rounds 3] [--write]`: what raising a GPU-delta frame's auto limit costs
 * (forced `perturbation`, float32 deltas, on each backend). The view (`minibrotRaiseDocument`) is one whose
 * own pixels raise the probe's limit by doublings. Against the raised frame, in the same page and run,
 * alternating: the same view rendered whole at each limit of its raise (what a raise that computes the view
 * again costs), and at the final limit alone. Another view is drawn before each render, so none finds the
 * last frame's channels. `--write` writes the `gpuraise` section of `bench/results.md`.
 */
import type { Page } from '@playwright/test';
import { withRenderPage } from '../cli/app.ts';
import { minibrotRaiseDocument } from '../tests/support/referenceCases.ts';
import { writeSection } from './results.ts';
import { median } from './stats.ts';

const args = process.argv.slice(2);
const ROUNDS = Number(args[args.indexOf('--rounds') + 1] ?? 3) || 3;
const WRITE = args.includes('--write');

interface Drawn {
  readonly renderMs: number;
  readonly iterations: number;
  readonly raisedFrom?: number;
  readonly atLimit: number;
  readonly resumed?: number;
}

async function draw(page: Page, iterations: number | 'auto', backend: string): Promise<Drawn> {
  const run = (doc: unknown) =>
    page.evaluate(
      async ({ text, backend }) => {
        const out = await window.chaosRender!.channels(text, { backend });
        if (!out.ok) return { error: out.error };
        return {
          renderMs: out.renderMs,
          iterations: out.limit?.iterations ?? 0,
          atLimit: out.limit?.atLimit ?? 0,
          ...(out.limit?.raisedFrom !== undefined ? { raisedFrom: out.limit.raisedFrom } : {}),
          ...(out.resumedPixels !== undefined ? { resumed: out.resumedPixels } : {}),
        };
      },
      { text: JSON.stringify(doc), backend },
    );
  await run(minibrotRaiseDocument(500));
  const r = await run(minibrotRaiseDocument(iterations));
  if ('error' in r) throw new Error(`${backend}: ${r.error}`);
  return r;
}

const rows = await withRenderPage(async (page) => {
  const out: string[] = [];
  for (const backend of ['webgl2', 'webgpu']) {
    // warm: every program compiled once
    await draw(page, 'auto', backend);
    const times = { raise: [] as number[], restart: [] as number[], single: [] as number[] };
    let last: Drawn | undefined;
    let limits: number[] = [];
    for (let round = 0; round < ROUNDS; round++) {
      const raised = await draw(page, 'auto', backend);
      if (raised.raisedFrom === undefined) throw new Error(`${backend}: the view was not raised`);
      last = raised;
      times.raise.push(raised.renderMs);
      limits = [];
      for (let l = raised.raisedFrom; l <= raised.iterations; l *= 2) limits.push(l);
      let restart = 0;
      for (const limit of limits) {
        const whole = await draw(page, limit, backend);
        restart += whole.renderMs;
        if (limit === raised.iterations) times.single.push(whole.renderMs);
      }
      times.restart.push(restart);
    }
    const [raise, restart, single] = [median(times.raise), median(times.restart), median(times.single)];
    const s = (ms: number) => (ms / 1000).toFixed(2);
    out.push(
      `| ${backend} | ${limits.join(' → ')} | ${(100 * last!.atLimit).toFixed(2)} % | ${last!.resumed ?? 0} | ` +
        `${s(raise)} | ${s(restart)} | ${s(single)} | ${(raise / restart).toFixed(2)} |`,
    );
    console.log(out.at(-1));
  }
  return out;
});

const markdown = [
  '## Raising a GPU-delta frame’s limit (`npm run bench:gpuraise`)',
  '',
  `The minibrot view of \`minibrotRaiseDocument\` (90×320, float32 deltas forced), its auto limit raised from its own pixels; medians of ${ROUNDS} rounds in one page. "continued": the raised frame, whose raises iterate again only the pixels with a checkpoint or at the limit; "each limit whole": the view rendered at every limit of the raise, what a raise computing the view again costs; "final alone": the final limit's frame rendered once.`,
  '',
  '| backend | limits | at the final limit | pixels continued | continued (s) | each limit whole (s) | final alone (s) | continued / whole |',
  '|---|---|---|---|---|---|---|---|',
  ...rows,
].join('\n');
console.log(markdown);
if (WRITE) writeSection('bench/results.md', 'gpuraise', markdown);
