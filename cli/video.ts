import { writeFile } from 'node:fs/promises';
import { resolve } from 'node:path';
import { parseArgs } from 'node:util';
import { timeline } from '../src/document/animation/timeline.ts';
import { BACKENDS } from '../src/document/schema.ts';
import type { EncoderChoice } from '../src/export/video/exportVideo.ts';
import type { VideoFormat } from '../src/export/video/videoConfig.ts';
import type { VideoRequestOptions } from '../src/export/renderApi.ts';
import { RenderPageError, withRenderPage } from './app.ts';
import { attachDashValues, describeArgsError } from './args.ts';
import { describeCliFailure, prepareOutput } from './output.ts';
import { loadDocument } from './source.ts';

/**
 * `npm run render -- DOC --video OUT.mp4|OUT.webm|OUT.gif [--encoder auto|webcodecs|ffmpeg] [--width W
 * --height H] [--backend auto|webgl2|webgpu]`: exports the whole animation with the built app in headless Chromium and prints one JSON
 * line like the image export's, with `frames` and `ms`.
 */
export const VIDEO_USAGE =
  'usage: npm run render -- DOC --video OUT.mp4|OUT.webm|OUT.gif [--encoder auto|webcodecs|ffmpeg] [--width W --height H] [--backend auto|webgl2|webgpu]';

export interface VideoCliArgs {
  readonly doc: string;
  readonly out: string;
  readonly options: VideoRequestOptions;
}

const ENCODERS: readonly EncoderChoice[] = ['auto', 'webcodecs', 'ffmpeg'];

const VIDEO_OPTIONS = {
  video: { type: 'string' },
  encoder: { type: 'string' },
  width: { type: 'string' },
  height: { type: 'string' },
  backend: { type: 'string' },
} as const;

export function parseVideoArgs(
  argv: readonly string[],
): { ok: true; args: VideoCliArgs } | { ok: false; error: string } {
  let parsed;
  try {
    parsed = parseArgs({
      args: attachDashValues(argv, VIDEO_OPTIONS),
      allowPositionals: true,
      strict: true,
      options: VIDEO_OPTIONS,
    });
  } catch (error) {
    return { ok: false, error: describeArgsError(error, VIDEO_USAGE) };
  }
  const { values, positionals } = parsed;
  if (positionals.length !== 1)
    return { ok: false, error: `expected one DOC (a .json file or a share URL); ${VIDEO_USAGE}` };
  const format = /\.(mp4|webm|gif)$/i.exec(values.video ?? '')?.[1]?.toLowerCase() as VideoFormat | undefined;
  if (!values.video || !format) {
    return {
      ok: false,
      error: `--video: expected a file name ending in .mp4, .webm or .gif, got ${JSON.stringify(values.video ?? '')}`,
    };
  }
  const encoder = values.encoder ?? 'auto';
  if (!(ENCODERS as readonly string[]).includes(encoder)) {
    return {
      ok: false,
      error: `--encoder: expected one of ${ENCODERS.join(', ')}, got ${JSON.stringify(encoder)}`,
    };
  }
  if (values.backend !== undefined && !(BACKENDS as readonly string[]).includes(values.backend)) {
    return {
      ok: false,
      error: `--backend: expected one of ${BACKENDS.join(', ')}, got ${JSON.stringify(values.backend)}`,
    };
  }
  const sizes: { width?: number; height?: number } = {};
  for (const key of ['width', 'height'] as const) {
    const text = values[key];
    if (text === undefined) continue;
    if (!/^\d+$/.test(text) || Number(text) < 2 || Number(text) > 8192) {
      return {
        ok: false,
        error: `--${key}: expected an integer from 2 to 8192, got ${JSON.stringify(text)}`,
      };
    }
    sizes[key] = Number(text);
  }
  return {
    ok: true,
    args: {
      doc: positionals[0]!,
      out: values.video,
      options: {
        format,
        encoder: encoder as EncoderChoice,
        ...sizes,
        ...(values.backend !== undefined ? { backend: values.backend } : {}),
      },
    },
  };
}

type Outcome = Record<string, unknown> & { ok: boolean };

async function exportClip(args: VideoCliArgs): Promise<Outcome> {
  const loaded = await loadDocument(args.doc);
  if (!loaded.ok) return { ok: false, error: loaded.error };
  const problem = await prepareOutput('--video', args.out);
  if (problem) return { ok: false, error: problem };
  const start = performance.now();
  try {
    return await withRenderPage(async (page) => {
      const video = await page.evaluate(([d, o]) => window.chaosRender!.video(d, o), [
        JSON.stringify(loaded.doc),
        args.options,
      ] as const);
      if (!video.ok) return { ok: false, error: video.error };
      const out = resolve(args.out);
      await writeFile(out, Buffer.from(video.base64, 'base64'));
      const round = (ms: number) => Math.round(ms * 10) / 10;
      return {
        ok: true,
        out,
        width: video.width,
        height: video.height,
        format: video.format,
        encoder: video.encoder,
        frames: video.frames,
        fps: video.fps,
        duration: timeline(loaded.doc).duration,
        renderMs: round(video.renderMs),
        encodeMs: round(video.encodeMs),
        backends: video.backends,
        ms: round(performance.now() - start),
      };
    });
  } catch (error) {
    if (error instanceof RenderPageError) return { ok: false, error: error.message };
    throw error;
  }
}

/** Entry from `cli/render.ts` when `--video` is given; returns the exit code after printing the JSON line. */
export async function videoMain(argv: readonly string[]): Promise<number> {
  const parsed = parseVideoArgs(argv);
  let outcome: Outcome;
  if (!parsed.ok) outcome = { ok: false, error: parsed.error };
  else {
    try {
      outcome = await exportClip(parsed.args);
    } catch (error) {
      process.stderr.write(`${error instanceof Error ? (error.stack ?? error.message) : String(error)}\n`);
      outcome = { ok: false, error: describeCliFailure(error, [{ flag: '--video', path: parsed.args.out }]) };
    }
  }
  process.stdout.write(`${JSON.stringify(outcome)}\n`);
  return outcome.ok ? 0 : 1;
}
