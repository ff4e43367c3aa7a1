import { parseDocument } from '../../document/document.ts';
import { blobToBase64 } from '../base64.ts';
import type { RenderFailure } from '../renderApi.ts';
import type { EncoderChoice, EncoderName } from './exportVideo.ts';
import { VIDEO_FORMATS, type VideoFormat } from './videoConfig.ts';

/** `window.chaosRender.video`: the command line and browser tests export whole animations through it. */
export interface VideoRequestOptions {
  readonly format?: VideoFormat;
  readonly encoder?: EncoderChoice;
  /** video size (default: the document's resolution, or its width × height) */
  readonly width?: number;
  readonly height?: number;
  /** render all frames before encoding, so `encodeMs` is the encoder's alone */
  readonly separateStages?: boolean;
}

export type VideoResult =
  | {
      readonly ok: true;
      readonly base64: string;
      readonly mimeType: string;
      readonly format: VideoFormat;
      readonly encoder: EncoderName;
      readonly frames: number;
      readonly width: number;
      readonly height: number;
      readonly fps: number;
      readonly ms: number;
      readonly renderMs: number;
      readonly encodeMs: number;
    }
  | RenderFailure;

const ENCODERS: readonly EncoderChoice[] = ['auto', 'webcodecs', 'ffmpeg'];

function checkOptions(opts: VideoRequestOptions): string | undefined {
  if (opts.format !== undefined && !VIDEO_FORMATS.includes(opts.format)) {
    return `format: expected one of ${VIDEO_FORMATS.map((f) => `"${f}"`).join(', ')}`;
  }
  if (opts.encoder !== undefined && !ENCODERS.includes(opts.encoder)) {
    return `encoder: expected one of ${ENCODERS.map((f) => `"${f}"`).join(', ')}`;
  }
  for (const key of ['width', 'height'] as const) {
    const v = opts[key];
    if (v !== undefined && (!Number.isInteger(v) || v < 2 || v > 8192))
      return `${key}: expected an integer from 2 to 8192`;
  }
  return undefined;
}

export async function videoRequest(doc: unknown, opts: VideoRequestOptions = {}): Promise<VideoResult> {
  const problem = checkOptions(opts ?? {});
  if (problem) return { ok: false, error: problem };
  let json = doc;
  if (typeof doc === 'string') {
    try {
      json = JSON.parse(doc);
    } catch (error) {
      return { ok: false, error: `not valid JSON: ${(error as Error).message}` };
    }
  }
  const parsed = parseDocument(json);
  if (!parsed.ok) return { ok: false, error: parsed.errors.join('; ') };
  try {
    const { exportVideoWithStats } = await import('./exportVideo.ts');
    const { blob, stats } = await exportVideoWithStats(parsed.doc, opts);
    return {
      ok: true,
      base64: await blobToBase64(blob),
      mimeType: blob.type,
      format: stats.config.format,
      encoder: stats.encoder,
      frames: stats.config.frames,
      width: stats.config.width,
      height: stats.config.height,
      fps: stats.config.fps,
      ms: stats.ms,
      renderMs: stats.renderMs,
      encodeMs: stats.encodeMs,
    };
  } catch (error) {
    return { ok: false, error: error instanceof Error ? error.message : String(error) };
  }
}
