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

export interface PaceClock {
  readonly now: () => number;
  readonly later: (run: () => void, ms: number) => () => void;
}

const realClock: PaceClock = {
  now: () => performance.now(),
  later(run, ms) {
    const timer = setTimeout(run, ms);
    return () => clearTimeout(timer);
  },
};

export function paced<T>(
  show: (value: T) => void,
  intervalMs: number,
  clock: PaceClock = realClock,
): Paced<T> {
  let shownAt = -Infinity;
  let waiting: { value: T } | undefined;
  let cancel: (() => void) | undefined;
  const showNow = (value: T): void => {
    cancel?.();
    cancel = undefined;
    waiting = undefined;
    shownAt = clock.now();
    show(value);
  };
  return {
    set(value) {
      const since = clock.now() - shownAt;
      if (since >= intervalMs) return showNow(value);
      waiting = { value };
      cancel ??= clock.later(() => {
        cancel = undefined;
        if (waiting) showNow(waiting.value);
      }, intervalMs - since);
    },
    now: showNow,
  };
}
