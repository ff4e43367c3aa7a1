import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { paced } from '../../src/ui/paced.ts';

describe('paced', () => {
  // the fake timers drive performance.now() and setTimeout together, from 0 at each test's start
  let start = 0;
  const clock = () => performance.now() - start;
  beforeEach(() => {
    vi.useFakeTimers();
    start = performance.now();
  });
  afterEach(() => vi.useRealTimers());

  it('shows the first value at once and the latest of those set within an interval at its end', () => {
    const shown: [number, number][] = [];
    const p = paced((v: number) => shown.push([clock(), v]), 500);
    p.set(1);
    vi.advanceTimersByTime(100);
    p.set(2);
    vi.advanceTimersByTime(100);
    p.set(3);
    expect(shown).toEqual([[0, 1]]);
    vi.advanceTimersByTime(300);
    expect(shown).toEqual([
      [0, 1],
      [500, 3],
    ]);
    // nothing set since: nothing shown
    vi.advanceTimersByTime(2000);
    expect(shown).toHaveLength(2);
    // an interval long past: shown at once
    p.set(4);
    expect(shown.at(-1)).toEqual([2500, 4]);
  });

  it('never shows two values closer than the interval under a stream of sets', () => {
    const at: number[] = [];
    let last = -1;
    const p = paced((v: number) => {
      at.push(clock());
      last = v;
    }, 500);
    for (let k = 0; k < 400; k++) {
      p.set(k);
      vi.advanceTimersByTime(7);
    }
    vi.advanceTimersByTime(500);
    // the sets span 0–2793 ms: a show each 500 ms, the last set's at the end of its interval
    expect(at).toEqual([0, 500, 1000, 1500, 2000, 2500, 3000]);
    expect(last).toBe(399);
  });

  it('shows a value set with now() at once and drops the one waiting', () => {
    const shown: number[] = [];
    const p = paced((v: number) => shown.push(v), 500);
    p.set(1);
    vi.advanceTimersByTime(100);
    p.set(2);
    p.now(9);
    vi.advanceTimersByTime(1000);
    expect(shown).toEqual([1, 9]);
    // the interval restarts at now(): a set right after it waits
    p.set(10);
    expect(shown).toEqual([1, 9, 10]);
    p.set(11);
    vi.advanceTimersByTime(499);
    expect(shown).toEqual([1, 9, 10]);
    vi.advanceTimersByTime(1);
    expect(shown).toEqual([1, 9, 10, 11]);
  });
});
