import { parseDocument, parseJson } from '../../document/document.ts';
import { BACKENDS } from '../../document/schema.ts';
import { blobToBase64 } from '../base64.ts';
import type { VideoRequestOptions, VideoResult, VideoStatus } from '../renderApi.ts';
import type { EncoderChoice } from './exportVideo.ts';
import { VIDEO_FORMATS } from './videoConfig.ts';

/** `window.chaosRender.video`: the command line and browser tests export whole animations through it. */

const ENCODERS: readonly EncoderChoice[] = ['auto', 'webcodecs', 'ffmpeg'];

// Running exports by id, and the outcome of the last few (a status is a few numbers; the frames, encoder and
// GPU context are freed by the export itself when it ends).
const controllers = new Map<string, AbortController>();
const statuses = new Map<string, VideoStatus>();
const KEPT_STATUSES = 16;

function setStatus(id: string, status: VideoStatus): void {
  statuses.delete(id);
  statuses.set(id, status);
  for (const old of statuses.keys()) {
    if (statuses.size <= KEPT_STATUSES) break;
    if (!controllers.has(old)) statuses.delete(old);
  }
}

export function videoStatus(id: string): VideoStatus | undefined {
  return statuses.get(id);
}

/** Stops the running export `id` at once; false when no export of that id is running. */
export function cancelVideo(id: string): boolean {
  const controller = controllers.get(id);
  if (!controller) return false;
  controller.abort(new DOMException('video export cancelled', 'AbortError'));
  return true;
}

function checkOptions(opts: VideoRequestOptions): string | undefined {
  if (opts.format !== undefined && !VIDEO_FORMATS.includes(opts.format)) {
    return `format: expected one of ${VIDEO_FORMATS.map((f) => `"${f}"`).join(', ')}`;
  }
  if (opts.encoder !== undefined && !ENCODERS.includes(opts.encoder)) {
    return `encoder: expected one of ${ENCODERS.map((f) => `"${f}"`).join(', ')}`;
  }
  if (opts.backend !== undefined && !(BACKENDS as readonly string[]).includes(opts.backend))
    return `backend: expected one of ${BACKENDS.map((b) => `"${b}"`).join(', ')}`;
  if (opts.id !== undefined && (typeof opts.id !== 'string' || opts.id.length === 0 || opts.id.length > 100))
    return 'id: expected a string of 1 to 100 characters';
  for (const key of ['width', 'height'] as const) {
    const v = opts[key];
    if (v !== undefined && (!Number.isInteger(v) || v < 2 || v > 8192))
      return `${key}: expected an integer from 2 to 8192`;
  }
  return undefined;
}

export async function videoRequest(doc: unknown, opts: VideoRequestOptions = {}): Promise<VideoResult> {
  const problem = checkOptions(opts ?? {});
  const backend = BACKENDS.find((b) => b === opts.backend);
  if (problem) return { ok: false, error: problem };
  let json = doc;
  if (typeof doc === 'string') {
    const parsed = parseJson(doc);
    if (!parsed.ok) return { ok: false, error: parsed.error };
    json = parsed.value;
  }
  const parsed = parseDocument(json);
  if (!parsed.ok) return { ok: false, error: parsed.errors.join('; ') };
  // the option stands for the document's own setting, as a still's `backend` does
  const animation = backend ? { ...parsed.doc, settings: { ...parsed.doc.settings, backend } } : parsed.doc;
  const id = opts?.id;
  if (id !== undefined && controllers.has(id))
    return { ok: false, error: `id: an export named ${id} is running` };
  const controller = new AbortController();
  let last: VideoStatus = { state: 'running', frame: 0, frames: 0, stage: 'starting' };
  if (id !== undefined) {
    controllers.set(id, controller);
    setStatus(id, last);
  }
  const track = (status: VideoStatus) => {
    last = status;
    if (id !== undefined) setStatus(id, status);
  };
  try {
    const { exportVideoWithStats } = await import('./exportVideo.ts');
    const { blob, stats } = await exportVideoWithStats(animation, {
      ...opts,
      signal: controller.signal,
      onProgress: ({ stage, frame, frames }) => track({ state: 'running', stage, frame, frames }),
    });
    track({ ...last, state: 'done' });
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
      backends: stats.backends,
    };
  } catch (error) {
    track({ ...last, state: controller.signal.aborted ? 'cancelled' : 'failed' });
    if (!controller.signal.aborted) console.error('video export failed', error);
    const { describeVideoFailure } = await import('./videoFailure.ts');
    return {
      ok: false,
      error: controller.signal.aborted ? 'video export cancelled' : describeVideoFailure(error),
    };
  } finally {
    if (id !== undefined) controllers.delete(id);
  }
}
