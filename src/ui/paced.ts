/**
 * A value shown at most once per interval (a page that changes less often draws fewer frames): the latest
 * value set in between is shown when the interval ends, so the last one is never lost.
 */
export interface Paced<T> {
  /** shows `value` now if the interval since the last show has passed, else at its end */
  set(value: T): void;
  /** shows `value` now (a change of state the page must show at once), dropping one that waits */
  now(value: T): void;
}

export function paced<T>(show: (value: T) => void, intervalMs: number): Paced<T> {
  let shownAt = -Infinity;
  // the value to show at the interval's end, with its timer
  let waiting: { value: T; readonly timer: ReturnType<typeof setTimeout> } | undefined;
  const now = (value: T): void => {
    if (waiting) clearTimeout(waiting.timer);
    waiting = undefined;
    shownAt = performance.now();
    show(value);
  };
  return {
    set(value) {
      const since = performance.now() - shownAt;
      if (since >= intervalMs) now(value);
      else if (waiting) waiting.value = value;
      else waiting = { value, timer: setTimeout(() => now(waiting!.value), intervalMs - since) };
    },
    now,
  };
}
