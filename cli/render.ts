import { open, rename, rm, writeFile } from 'node:fs/promises';
import { resolve } from 'node:path';
import type { Page } from '@playwright/test';
import { prepareRender } from '../src/export/prepare.ts';
import type { RenderRequestOptions } from '../src/export/renderApi.ts';
import { parseCliArgs, USAGE, type CliArgs } from './args.ts';
import { describeCliFailure, prepareOutput } from './output.ts';
import { loadDocument } from './source.ts';

/**
 * `npm run render -- DOC --out FILE.png`: renders a document with the built app in headless Chromium and
 * prints one JSON line, `{"ok":true,…}` or `{"ok":false,"error":…}` (exit code 1).
 */

type Outcome = Record<string, unknown> & { ok: boolean };

class CliError extends Error {}

async function render(args: CliArgs): Promise<Outcome> {
  const loaded = await loadDocument(args.doc);
  if (!loaded.ok) throw new CliError(loaded.error);
  const options: RenderRequestOptions = {
    ...(args.keyframe !== undefined ? { keyframe: args.keyframe } : {}),
    ...(args.width !== undefined ? { width: args.width } : {}),
    ...(args.height !== undefined ? { height: args.height } : {}),
    ...(args.precision !== undefined ? { precision: args.precision } : {}),
    ...(args.backend !== undefined ? { backend: args.backend } : {}),
  };
  // The same checks the page makes, here first so bad input costs no build and no browser.
  const prepared = prepareRender(loaded.doc, options);
  if (!prepared.ok) throw new CliError(blameFlag(loaded.doc, options, prepared.error));
  const drawsLines = prepared.spec.renderer === 'canvas2d';
  if (args.format === 'svg' && !drawsLines) {
    throw new CliError(
      `--out: .svg is for line drawings; this document renders pixels with ${prepared.spec.method.id} (use .png)`,
    );
  }
  if (args.raw !== undefined && drawsLines) {
    throw new CliError(
      `--raw: raw data needs an escape-time scene; render method ${prepared.spec.method.id} draws lines`,
    );
  }
  for (const [flag, file] of [['--out', args.out] as const, ['--raw', args.raw] as const]) {
    const problem = file === undefined ? undefined : await prepareOutput(flag, file);
    if (problem) throw new CliError(problem);
  }

  // Loaded only now: vite and Playwright take seconds to import, and bad input needs neither.
  const { withRenderPage, RenderPageError } = await import('./app.ts');
  try {
    return await withRenderPage((page) => renderOnPage(page, args, loaded.doc, options));
  } catch (error) {
    throw error instanceof RenderPageError ? new CliError(error.message) : error;
  }
}

/**
 * The document itself was valid when loaded, so a refusal here comes from a flag: the message names the
 * first flag refused on its own, in place of the document field it was checked as.
 */
function blameFlag(doc: unknown, options: RenderRequestOptions, error: string): string {
  for (const [key, value] of Object.entries(options)) {
    const alone = prepareRender(doc, { [key]: value });
    if (!alone.ok) return `--${key}: ${alone.error.replace(/^[\w.[\]]+: /, '')}`;
  }
  return error;
}

async function renderOnPage(
  page: Page,
  args: CliArgs,
  doc: unknown,
  options: RenderRequestOptions,
): Promise<Outcome> {
  const out = resolve(args.out);
  const image =
    args.format === 'svg'
      ? await page.evaluate(([d, o]) => window.chaosRender!.svg(d, o), [doc, options] as const)
      : await streamPng(page, out, doc, options);
  if (!image.ok) throw new CliError(image.error);
  if ('svg' in image) await writeFile(out, image.svg);
  const outcome: Outcome = {
    ok: true,
    out,
    width: image.width,
    height: image.height,
    backend: image.backend,
    ...(image.backendReason ? { backendReason: image.backendReason } : {}),
    precision: image.precision,
    renderMs: Math.round(image.renderMs * 10) / 10,
  };
  // a perturbation render says where its time went
  if (image.deep) {
    outcome.deep = Object.fromEntries(
      Object.entries(image.deep).map(([key, value]) => [
        key,
        key.endsWith('Ms') ? Math.round(value * 10) / 10 : value,
      ]),
    );
  }
  if ('limit' in image && image.limit) outcome.limit = image.limit;
  if (args.raw !== undefined) {
    const raw = await page.evaluate(([d, o]) => window.chaosRender!.raw(d, o), [doc, options] as const);
    if (!raw.ok) throw new CliError(`--raw: ${raw.error}`);
    const rawPath = resolve(args.raw);
    await writeFile(rawPath, Buffer.from(raw.base64, 'base64'));
    outcome.raw = rawPath;
    outcome.rawRenderMs = Math.round(raw.renderMs * 10) / 10;
  }
  if (image.notices.length) outcome.notices = image.notices;
  return outcome;
}

/**
 * The PNG streamed from the page into `out` piece by piece (any size, bounded memory): written to a `.part`
 * file beside it and renamed once complete, so a failed render leaves no truncated image.
 */
async function streamPng(page: Page, out: string, doc: unknown, options: RenderRequestOptions) {
  // the folder exists: `prepareOutput` made it before the browser started
  const part = `${out}.part`;
  const file = await open(part, 'w');
  let result;
  try {
    await page.exposeFunction('chaosPngSink', async (base64: string) => {
      await file.write(Buffer.from(base64, 'base64'));
    });
    result = await page.evaluate(([d, o]) => window.chaosRender!.pngTo(d, 'chaosPngSink', o), [
      doc,
      options,
    ] as const);
  } finally {
    await file.close();
    if (!result?.ok) await rm(part, { force: true });
  }
  if (result.ok) await rename(part, out);
  return result;
}

async function main(argv: readonly string[]): Promise<number> {
  // Whole animations: H8's video export, with its own flags (`--video OUT.mp4`).
  if (argv.includes('--video') || argv.some((a) => a.startsWith('--video=')))
    return (await import('./video.ts')).videoMain(argv);
  const parsed = parseCliArgs(argv);
  if (parsed.ok && 'help' in parsed) {
    process.stdout.write(`${USAGE}\n`);
    return 0;
  }
  let outcome: Outcome;
  if (!parsed.ok) outcome = { ok: false, error: parsed.error };
  else {
    try {
      outcome = await render(parsed.args);
    } catch (error) {
      if (error instanceof CliError) outcome = { ok: false, error: error.message };
      else {
        process.stderr.write(`${error instanceof Error ? (error.stack ?? error.message) : String(error)}\n`);
        const outputs = [
          { flag: '--out', path: parsed.args.out },
          ...(parsed.args.raw === undefined ? [] : [{ flag: '--raw', path: parsed.args.raw }]),
        ];
        outcome = { ok: false, error: describeCliFailure(error, outputs) };
      }
    }
  }
  process.stdout.write(`${JSON.stringify(outcome)}\n`);
  return outcome.ok ? 0 : 1;
}

process.exitCode = await main(process.argv.slice(2));
