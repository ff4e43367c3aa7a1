import { timeline } from '../document/animation/timeline.ts';
import type { ChaosDocument } from '../document/schema.ts';
import type { VideoProgress } from '../export/video/exportVideo.ts';
import { el } from './dom.ts';

/**
 * "Export video": renders the document's animation off screen at the video's resolution (never the
 * window's) and downloads the file. While it runs a progress bar shows the frame count and the time left,
 * and Cancel stops it at once (the export frees its GPU context and encoder). The export module and its
 * encoders load only when an export starts.
 */
export interface VideoExportContext {
  readonly store: { readonly document: ChaosDocument; subscribe(observer: () => void): () => void };
  /** Reports a failed export (the app's message area). */
  failed(message: string): void;
}

export type VideoExportState = 'idle' | 'running' | 'done' | 'cancelled' | 'error';

export interface VideoExportControl {
  readonly state: VideoExportState;
  destroy(): void;
}

/** "3 s left", "1 min 20 s left"; nothing until a frame has been timed. */
export function timeLeft(etaMs: number | undefined): string {
  if (etaMs === undefined || !Number.isFinite(etaMs)) return '';
  const s = Math.max(0, Math.ceil(etaMs / 1000));
  return s < 60 ? `${s} s left` : `${Math.floor(s / 60)} min ${s % 60} s left`;
}

export function progressText(p: Pick<VideoProgress, 'stage' | 'frame' | 'frames' | 'etaMs'>): string {
  const left = timeLeft(p.etaMs);
  const what = p.stage === 'encoding' ? 'encoding' : `frame ${p.frame} / ${p.frames}`;
  return left ? `${what} · ${left}` : what;
}

const EXTENSION = { mp4: 'mp4', webm: 'webm', gif: 'gif' } as const;

export function mountVideoExport(host: HTMLElement, ctx: VideoExportContext): VideoExportControl {
  const start = el('button', {
    type: 'button',
    'data-action': 'export-video',
    title: 'Export the animation as a video file',
    text: 'Export video',
  });
  const bar = el('progress', { max: 1, value: 0, 'aria-label': 'Video export progress' });
  const label = el('output', { 'data-role': 'video-progress' });
  const cancel = el('button', {
    type: 'button',
    'data-action': 'cancel-video',
    title: 'Stop the video export',
    text: 'Cancel',
  });
  const running = el('span', { class: 'video-export-progress' }, [bar, label, cancel]);
  const root = el('div', { class: 'chaos-video-export' }, [start, running]);
  host.append(root);

  let state: VideoExportState = 'idle';
  let controller: AbortController | undefined;
  const setState = (next: VideoExportState, text = '') => {
    state = next;
    root.dataset.videoExport = next;
    running.hidden = next !== 'running';
    start.hidden = next === 'running';
    if (next !== 'running') label.value = text;
  };
  const configure = () => {
    start.disabled = timeline(ctx.store.document).frames < 2;
  };

  const run = async () => {
    const doc = ctx.store.document;
    controller = new AbortController();
    const { signal } = controller;
    const frames = timeline(doc).frames;
    bar.max = frames;
    bar.value = 0;
    label.value = `frame 0 / ${frames}`;
    setState('running');
    try {
      const { exportVideoWithStats } = await import('../export/video/exportVideo.ts');
      const { blob, stats } = await exportVideoWithStats(doc, {
        signal,
        onProgress: (p) => {
          bar.value = p.frame;
          label.value = progressText(p);
        },
      });
      download(blob, `chaos.${EXTENSION[stats.config.format]}`);
      setState('done', `${stats.config.frames} frames in ${(stats.ms / 1000).toFixed(1)} s`);
    } catch (error) {
      if (signal.aborted) {
        setState('cancelled', 'Video export cancelled');
        return;
      }
      console.error('video export failed', error);
      const { describeVideoFailure } = await import('../export/video/videoFailure.ts');
      const message = describeVideoFailure(error);
      setState('error', message);
      ctx.failed(message);
    } finally {
      controller = undefined;
    }
  };

  start.addEventListener('click', () => void run());
  cancel.addEventListener('click', () => controller?.abort());
  const unsubscribe = ctx.store.subscribe(configure);
  configure();
  setState('idle');

  return {
    get state() {
      return state;
    },
    destroy() {
      controller?.abort();
      unsubscribe();
      root.remove();
    },
  };
}

function download(blob: Blob, name: string): void {
  const url = URL.createObjectURL(blob);
  const link = el('a', { href: url, download: name });
  document.body.append(link);
  link.click();
  link.remove();
  // The download reads the blob after the click returns; release it once the browser has had it.
  setTimeout(() => URL.revokeObjectURL(url), 30_000);
}
