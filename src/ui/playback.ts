import { sample, timeline } from '../document/animation/timeline.ts';
import { PlaybackClock } from './playbackClock.ts';
import type { ChaosDocument, Keyframe } from '../document/schema.ts';
import type { ViewSize } from '../plugins/types.ts';

/**
 * Timeline playback: play, pause and scrub through the animation. Each shown frame is `sample(doc, t)`,
 * the same function the video export uses, rendered by the app at a reduced size so playback keeps up.
 * While a frame renders, later ticks are dropped rather than queued.
 */
export interface PlaybackContext {
  /** the open document and its changes (a `DocumentStore` fits) */
  readonly store: { readonly document: ChaosDocument; subscribe(observer: () => void): () => void };
  /** Draws a sampled keyframe at the given (reduced) size in the app's view; resolves once drawn. */
  showFrame(
    keyframe: Keyframe,
    size: ViewSize,
    info: { readonly time: number; readonly frame: number },
  ): Promise<void>;
  /** Playback paused or scrubbing ended: the app may show the edited keyframe again. */
  release?(): void;
  /** fraction of the document's size the preview renders at (default ½, at most 640 pixels wide) */
  readonly previewScale?: number;
}

export interface Playback {
  play(): void;
  pause(): void;
  seek(seconds: number): void;
  readonly playing: boolean;
  readonly time: number;
  /** Stops playback and removes the controls. */
  destroy(): void;
}

export function previewSize(doc: ChaosDocument, scale = 0.5): ViewSize {
  const { width, height } = doc.settings;
  const factor = Math.min(scale, 640 / width, 1);
  return { width: Math.max(1, Math.round(width * factor)), height: Math.max(1, Math.round(height * factor)) };
}

export function mountPlayback(el: HTMLElement, ctx: PlaybackContext): Playback {
  const root = document.createElement('div');
  root.className = 'chaos-playback';
  root.dataset.playback = 'paused';
  const button = document.createElement('button');
  button.type = 'button';
  const slider = document.createElement('input');
  slider.type = 'range';
  slider.min = '0';
  slider.setAttribute('aria-label', 'Animation time');
  const label = document.createElement('output');
  root.append(button, slider, label);
  el.append(root);

  let doc = ctx.store.document;
  const clock = new PlaybackClock(0);
  let frameRequest: number | undefined;
  let drawing = false;
  let pending: number | undefined;

  const configure = () => {
    const tl = timeline(doc);
    clock.duration = Math.max(0, (tl.frames - 1) / tl.fps);
    slider.max = String(clock.duration);
    slider.step = String(1 / tl.fps);
    slider.disabled = tl.frames < 2;
    button.disabled = tl.frames < 2;
  };

  const update = (time: number) => {
    const tl = timeline(doc);
    const frame = Math.min(Math.round(time * tl.fps), tl.frames - 1);
    slider.value = String(time);
    label.value = `${time.toFixed(1)} s / ${clock.duration.toFixed(1)} s · frame ${frame + 1}/${tl.frames}`;
    button.textContent = clock.playing ? 'Pause' : 'Play';
    button.setAttribute('aria-label', clock.playing ? 'Pause animation' : 'Play animation');
    root.dataset.playback = clock.playing ? 'playing' : 'paused';
    return frame;
  };

  // One frame in flight at a time; the latest requested time wins.
  const show = (time: number) => {
    const frame = update(time);
    if (drawing) {
      pending = time;
      return;
    }
    drawing = true;
    const size = previewSize(doc, ctx.previewScale);
    void ctx
      .showFrame(sample(doc, time), size, { time, frame })
      .catch((error: unknown) => console.error('playback frame failed', error))
      .finally(() => {
        drawing = false;
        if (pending !== undefined) {
          const next = pending;
          pending = undefined;
          show(next);
        }
      });
  };

  const loop = () => {
    const { time, ended } = clock.tick(performance.now());
    const busy = drawing;
    if (!busy) show(time);
    else update(time);
    if (ended) {
      frameRequest = undefined;
      // The last frame is always drawn: queued behind the frame in flight if need be.
      if (busy) show(time);
      return;
    }
    frameRequest = requestAnimationFrame(loop);
  };

  const playback: Playback = {
    play() {
      if (clock.playing || clock.duration === 0) return;
      clock.play(performance.now());
      frameRequest ??= requestAnimationFrame(loop);
      update(clock.time(performance.now()));
    },
    pause() {
      clock.pause(performance.now());
      if (frameRequest !== undefined) cancelAnimationFrame(frameRequest);
      frameRequest = undefined;
      update(clock.time(performance.now()));
      ctx.release?.();
    },
    seek(seconds) {
      clock.seek(seconds, performance.now());
      show(clock.time(performance.now()));
    },
    get playing() {
      return clock.playing;
    },
    get time() {
      return clock.time(performance.now());
    },
    destroy() {
      if (frameRequest !== undefined) cancelAnimationFrame(frameRequest);
      frameRequest = undefined;
      unsubscribe();
      root.remove();
    },
  };

  button.addEventListener('click', () => (clock.playing ? playback.pause() : playback.play()));
  slider.addEventListener('input', () => playback.seek(Number(slider.value)));
  slider.addEventListener('change', () => {
    if (!clock.playing) ctx.release?.();
  });
  const unsubscribe = ctx.store.subscribe(() => {
    doc = ctx.store.document;
    configure();
    update(clock.time(performance.now()));
  });
  configure();
  update(0);
  return playback;
}
