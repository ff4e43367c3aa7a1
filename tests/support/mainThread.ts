import type { Page } from '@playwright/test';

/**
 * Shared by the e2e deep-render spec and `bench/deepFirst.ts`: what the main thread of a page did from its
 * first script on — its long tasks, its long animation frames with the scripts that made them long, and
 * the longest gap between animation frames — and the app's User Timing entries (`chaos:*`), to tell which
 * of them fell inside a render.
 */

/** A task, or an animation frame, over 50 ms (the browser reports none shorter). */
export interface LongEntry {
  readonly start: number;
  readonly duration: number;
}

/** A script of a long animation frame: where it came from and how long it ran. */
export interface FrameScript {
  readonly start: number;
  readonly duration: number;
  readonly invoker: string;
  readonly source: string;
}

export interface LongFrame extends LongEntry {
  readonly scripts: readonly FrameScript[];
  /** ms of the frame spent in its rendering update (style, layout, paint, commit), after its tasks */
  readonly rendering: number;
  /** of that, style and layout */
  readonly styleAndLayout: number;
}

/** A gap between two animation frames: `start` is the earlier one. */
export type FrameGap = LongEntry;

export interface TimingEntry {
  readonly name: string;
  readonly type: 'mark' | 'measure';
  readonly start: number;
  readonly duration: number;
  readonly detail: unknown;
}

export interface MainThread {
  readonly tasks: readonly LongEntry[];
  readonly frames: readonly LongFrame[];
  /** gaps between animation frames over 50 ms, in order */
  readonly gaps: readonly FrameGap[];
  readonly timings: readonly TimingEntry[];
  /** performance.timeOrigin of the page, ms since the epoch */
  readonly origin: number;
}

interface Recorder {
  tasks: LongEntry[];
  frames: LongFrame[];
  gaps: FrameGap[];
  last: number;
}

/** Records the main thread of every document `page` opens from now on, from its first script. */
export async function recordMainThread(page: Page): Promise<void> {
  // run from tsx (the benchmark), the functions below name their helpers with esbuild's __name
  await page.addInitScript('globalThis.__name ??= (fn) => fn');
  await page.addInitScript(() => {
    const state: Recorder = { tasks: [], frames: [], gaps: [], last: performance.now() };
    (window as unknown as { mainThread: Recorder }).mainThread = state;
    const frame = (t: number): void => {
      if (t - state.last > 50) state.gaps.push({ start: state.last, duration: t - state.last });
      state.last = t;
      requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) state.tasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
    try {
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) {
          const scripts = ((e as unknown as { scripts?: PerformanceEntry[] }).scripts ?? []).map((s) => {
            const script = s as PerformanceEntry & {
              invoker?: string;
              sourceURL?: string;
              sourceFunctionName?: string;
              sourceCharPosition?: number;
            };
            const file = (script.sourceURL ?? '').split('/').pop() ?? '';
            return {
              start: script.startTime,
              duration: script.duration,
              invoker: script.invoker ?? '',
              source: `${script.sourceFunctionName || '(anonymous)'} ${file}:${script.sourceCharPosition ?? -1}`,
            };
          });
          const timing = e as PerformanceEntry & { renderStart?: number; styleAndLayoutStart?: number };
          const frameEnd = e.startTime + e.duration;
          const rendering = timing.renderStart ? frameEnd - timing.renderStart : 0;
          const styleAndLayout = timing.styleAndLayoutStart ? frameEnd - timing.styleAndLayoutStart : 0;
          state.frames.push({ start: e.startTime, duration: e.duration, scripts, rendering, styleAndLayout });
        }
      }).observe({ type: 'long-animation-frame', buffered: true });
    } catch {
      // a browser without long animation frames still reports long tasks and frame gaps
    }
  });
}

/** What the current document's main thread did so far (`recordMainThread` must have been called). */
export function readMainThread(page: Page): Promise<MainThread> {
  return page.evaluate(() => {
    const state = (window as unknown as { mainThread: Recorder }).mainThread;
    const gaps = [...state.gaps];
    const open = performance.now() - state.last;
    if (open > 50) gaps.push({ start: state.last, duration: open });
    const timings = performance
      .getEntries()
      .filter((e) => e.name.startsWith('chaos:') && (e.entryType === 'mark' || e.entryType === 'measure'))
      .map((e) => ({
        name: e.name,
        type: e.entryType as 'mark' | 'measure',
        start: e.startTime,
        duration: e.duration,
        detail: (e as PerformanceMark).detail ?? null,
      }));
    return {
      tasks: state.tasks,
      frames: state.frames,
      gaps,
      timings,
      origin: performance.timeOrigin,
    };
  });
}

/** Entries of `entries` that overlap [from, to]. */
export function within<T extends LongEntry>(entries: readonly T[], from: number, to: number): T[] {
  return entries.filter((e) => e.start + e.duration > from && e.start < to);
}

/**
 * The span of a page's first full frame that its main-thread bounds are about: from the render's start
 * (the renderer made, its WebGL context one synchronous call of the browser's, seconds long on a software
 * GPU; and past the limit probe, where the frame waited for one) to the end of the frame; undefined before
 * a full frame is done.
 */
export function renderSpan(thread: MainThread): { readonly from: number; readonly to: number } | undefined {
  const first = (name: string) => thread.timings.find((t) => t.name === name);
  const full = first('chaos:full');
  if (!full) return undefined;
  const probe = first('chaos:limit-probe');
  const ready = first('chaos:renderer-ready')?.start ?? full.start;
  return {
    from: Math.max(ready, probe ? probe.start + probe.duration : ready),
    to: full.start + full.duration,
  };
}
