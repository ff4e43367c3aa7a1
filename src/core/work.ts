/**
 * The one cancellation error of a render: anything that stops because its signal fired (a tile loop, a BLA
 * build, a worker pool, a reference orbit) throws this, so callers test `name === 'AbortError'` or the signal.
 */
export class RenderAborted extends DOMException {
  constructor(what = 'render') {
    super(`${what} cancelled`, 'AbortError');
  }
}

/** Throws `RenderAborted` once the signal has fired. */
export function throwIfAborted(signal: AbortSignal | undefined, what?: string): void {
  if (signal?.aborted) throw new RenderAborted(what);
}

/**
 * How long work sliced on the main thread runs before the page gets a turn (`yieldToBrowser`): a slice
 * and a frame's own work fit in one frame, and a slice is long enough that the turns cost little.
 */
export const SLICE_MS = 8;

/** Lets input, progress and other frames in between long steps of work on the main thread. */
export function yieldToBrowser(): Promise<void> {
  return new Promise((resolve) => setTimeout(resolve, 0));
}
