import type { Page } from '@playwright/test';
import { renderApiReady, withRenderPage } from '../cli/app.ts';
import type { RenderRequestOptions } from '../src/export/renderApi.ts';
import { caseDocument } from '../tests/support/referenceCases.ts';
import type { BenchCase } from './accuracyCases.ts';
import { compareCounts, type ErrorStats } from '../tests/support/compareCounts.ts';

/**
 * GPU rows of the accuracy benchmark: each view rendered whole (W×H raw export) through the built
 * `render.html` in headless Chromium, one render per precision mode, counts read at the sample pixels.
 */
export interface GpuRow {
  readonly case: string;
  /** the precision the document asked for */
  readonly mode: string;
  /** set when the render finished */
  readonly result?: {
    /** the precision the renderer actually used */
    readonly used: string;
    readonly notices: readonly string[];
    readonly error: ErrorStats;
    /** `stats.ms`: reference orbit, compile, draws, correction */
    readonly renderMs: number;
    readonly compileMs: number;
    /** the whole `chaosRender.raw` call seen from the page, export packing included */
    readonly wallMs: number;
    readonly correctedRate?: number;
    /** perturbation: the largest backward error of the frame's counts, in pixels */
    readonly backwardMax?: number;
    /** reference orbit time from the render stats (deep renders only) */
    readonly referenceMs?: number;
    /** pixels of the whole image whose count is NaN (must be 0) */
    readonly nanPixels: number;
  };
  /** why there is no result: render time past the cap, or an error message */
  readonly skipped?: string;
}

export interface GpuOptions {
  /** per-render wall-clock cap; a render past it is abandoned (its page closed) and reported as capped */
  readonly capMs: number;
  readonly log: (line: string) => void;
}

/**
 * A one-pixel perturbation render elsewhere: the page keeps the last reference orbit, so without this a
 * mode would reuse the orbit of the mode before it and its time would leave the orbit out.
 */
export const EVICT_ORBIT = {
  format: 'chaos',
  version: 1,
  settings: { width: 1, height: 1 },
  keyframes: [
    {
      fractal: { type: 'mandelbrot', iterations: 2 },
      render: { method: 'complexPlot', center: ['0.3', '0.1'], scale: '1e-40' },
      shader: { type: 'smooth' },
    },
  ],
};

interface PageOutcome {
  readonly ok: boolean;
  readonly error?: string;
  readonly wallMs: number;
  readonly info?: {
    readonly renderMs: number;
    readonly compileMs: number;
    readonly precision: string;
    readonly notices: readonly string[];
    readonly corrected?: number;
    readonly referenceMs?: number;
    readonly backwardMax?: number;
  };
  readonly counts: number[];
  readonly nanPixels: number;
}

/** Runs in the page: renders, then keeps only the counts at `pixels` (indexes j·W + i) and the NaN tally. */
function renderInPage(
  page: Page,
  doc: unknown,
  opts: RenderRequestOptions,
  pixels: readonly number[],
): Promise<PageOutcome> {
  return page.evaluate(
    async ({ text, o, idx }): Promise<PageOutcome> => {
      const start = performance.now();
      const r = await window.chaosRender!.raw(text, o);
      const wallMs = performance.now() - start;
      if (!r.ok) return { ok: false, error: r.error, wallMs, counts: [], nanPixels: 0 };
      // decoded here, not by raw.ts's unpackCountClass in Node: only the samples leave the page, not ~2.4 MB
      // of base64 a render
      const binary = atob(r.base64);
      const bytes = new Uint8Array(binary.length);
      for (let k = 0; k < binary.length; k++) bytes[k] = binary.charCodeAt(k);
      const view = new DataView(bytes.buffer);
      let nanPixels = 0;
      for (let p = 0; p < bytes.length / 8; p++) if (Number.isNaN(view.getFloat32(8 * p, true))) nanPixels++;
      return {
        ok: true,
        wallMs,
        info: {
          renderMs: r.renderMs,
          compileMs: r.compileMs,
          precision: r.precision,
          notices: r.notices,
          ...(r.corrected === undefined ? {} : { corrected: r.corrected }),
          ...(r.deep === undefined
            ? {}
            : { referenceMs: r.deep.referenceMs, backwardMax: r.deep.backwardMax }),
        },
        counts: idx.map((p) => view.getFloat32(8 * p, true)),
        nanPixels,
      };
    },
    { text: JSON.stringify(doc), o: { ...opts }, idx: [...pixels] },
  );
}

/** The page, replaced by a fresh one when a render is abandoned. */
class Session {
  #page: Page;
  readonly #url: string;
  constructor(page: Page) {
    this.#page = page;
    this.#url = page.url();
  }

  async render(
    doc: unknown,
    opts: RenderRequestOptions,
    pixels: readonly number[],
    capMs: number,
  ): Promise<PageOutcome | 'capped'> {
    let timer: ReturnType<typeof setTimeout> | undefined;
    const cap = new Promise<'capped'>((done) => {
      timer = setTimeout(() => done('capped'), capMs);
    });
    const run = renderInPage(this.#page, doc, opts, pixels);
    // the closed page's pending evaluate rejects; nobody waits for it any more
    run.catch(() => undefined);
    try {
      const outcome = await Promise.race([run, cap]);
      if (outcome === 'capped') await this.#reopen();
      return outcome;
    } catch (error) {
      // the page crashed (e.g. out of memory): report it on this row, carry on with a fresh page
      await this.#reopen();
      const message = error instanceof Error ? error.message.split('\n')[0]! : String(error);
      return { ok: false, error: `the page failed: ${message}`, wallMs: 0, counts: [], nanPixels: 0 };
    } finally {
      clearTimeout(timer);
    }
  }

  async #reopen(): Promise<void> {
    // a page of browser.newPage() owns its context, which takes no second page: ask the browser
    const browser = this.#page.context().browser();
    if (!browser) throw new Error('the render page has no browser to reopen it in');
    await this.#page.close().catch(() => undefined);
    this.#page = await browser.newPage();
    await this.#page.goto(this.#url);
    await renderApiReady(this.#page);
  }
}

/** The browser and the WebGL renderer that drew, for the report (timings mean little without them). */
async function describeDevice(page: Page): Promise<string> {
  const browser = page.context().browser()?.version() ?? 'unknown browser';
  const gpu = await page.evaluate(() => {
    const gl = new OffscreenCanvas(1, 1).getContext('webgl2');
    if (!gl) return 'no WebGL2';
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    return String(gl.getParameter(ext ? ext.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  });
  return `Chromium ${browser}, WebGL2 renderer "${gpu}"`;
}

function seconds(ms: number): string {
  return ms >= 1000 ? `${(ms / 1000).toFixed(1)} s` : `${ms.toFixed(0)} ms`;
}

/** Renders every case with every mode (`auto` last), one after another on one GPU context. */
export async function runGpu(
  cases: readonly BenchCase[],
  modes: readonly string[],
  options: GpuOptions,
): Promise<{ rows: GpuRow[]; device: string }> {
  return withRenderPage(async (page) => {
    const device = await describeDevice(page);
    options.log(`device: ${device}`);
    const session = new Session(page);
    const rows: GpuRow[] = [];
    for (const c of cases) {
      const pixels = c.samples.map((s) => s.j * c.width + s.i);
      const cappedUsed = new Set<string>();
      for (const mode of modes) {
        const label = `${c.id.padEnd(22)} ${`gpu ${mode}`.padEnd(21)}`;
        if (mode === 'auto' && cappedUsed.size > 0) {
          // auto renders exactly like the forced mode it picks: do not wait past the cap twice
          const probe = await session.render(
            caseDocument(c, { iterations: 1 }),
            { precision: 'auto' },
            pixels,
            options.capMs,
          );
          const used = probe !== 'capped' && probe.ok ? probe.info!.precision : undefined;
          if (used && cappedUsed.has(used)) {
            const skipped = `uses ${used}, which ran past the ${seconds(options.capMs)} cap on this view`;
            options.log(`${label} skipped: ${skipped}`);
            rows.push({ case: c.id, mode, skipped });
            continue;
          }
        }
        await session.render(EVICT_ORBIT, { precision: 'perturbation' }, [0], options.capMs);
        const outcome = await session.render(caseDocument(c), { precision: mode }, pixels, options.capMs);
        if (outcome === 'capped') {
          const skipped = `capped: still rendering after ${seconds(options.capMs)}`;
          options.log(`${label} ${skipped}`);
          cappedUsed.add(mode);
          rows.push({ case: c.id, mode, skipped });
          continue;
        }
        if (!outcome.ok || !outcome.info) {
          const skipped = `error: ${outcome.error ?? 'no render info'}`;
          options.log(`${label} ${skipped}`);
          rows.push({ case: c.id, mode, skipped });
          continue;
        }
        const info = outcome.info;
        const error = compareCounts(c.samples, (_s, k) => outcome.counts[k]!);
        rows.push({
          case: c.id,
          mode,
          result: {
            used: info.precision,
            notices: info.notices,
            error,
            renderMs: info.renderMs,
            compileMs: info.compileMs,
            wallMs: outcome.wallMs,
            ...(info.corrected === undefined ? {} : { correctedRate: info.corrected / (c.width * c.height) }),
            ...(info.backwardMax === undefined ? {} : { backwardMax: info.backwardMax }),
            ...(info.referenceMs === undefined ? {} : { referenceMs: info.referenceMs }),
            nanPixels: outcome.nanPixels,
          },
        });
        options.log(
          `${label} → ${info.precision.padEnd(12)} mismatch ${(100 * error.mismatch).toFixed(1).padStart(5)} %  ` +
            `${seconds(info.renderMs)}` +
            (info.corrected ? `  corrected ${info.corrected}` : '') +
            (info.backwardMax === undefined ? '' : `  backward ${info.backwardMax.toExponential(1)} px`) +
            (outcome.nanPixels ? `  ${outcome.nanPixels} NaN pixels` : ''),
        );
      }
    }
    return { rows, device };
  });
}
