import { describe, expect, it } from 'vitest';
import { paced, type PaceClock } from '../../src/ui/paced.ts';

/** A clock the test moves by hand, with its timers run as it passes them. */
function drivenClock(): PaceClock & { advance(ms: number): void } {
  let now = 0;
  let timers: { at: number; run: () => void }[] = [];
  return {
    now: () => now,
    later(run, ms) {
      const timer = { at: now + ms, run };
      timers.push(timer);
      return () => (timers = timers.filter((t) => t !== timer));
    },
    advance(ms) {
      const until = now + ms;
      for (;;) {
        const due = timers.filter((t) => t.at <= until).sort((a, b) => a.at - b.at)[0];
        if (!due) break;
        timers = timers.filter((t) => t !== due);
        now = due.at;
        due.run();
      }
      now = until;
    },
  };
}

describe('paced', () => {
  it('shows the first value at once and the latest of those set within an interval at its end', () => {
    const clock = drivenClock();
    const shown: [number, number][] = [];
    const p = paced((v: number) => shown.push([clock.now(), v]), 500, clock);
    p.set(1);
    clock.advance(100);
    p.set(2);
    clock.advance(100);
    p.set(3);
    expect(shown).toEqual([[0, 1]]);
    clock.advance(300);
    expect(shown).toEqual([
      [0, 1],
      [500, 3],
    ]);
    // nothing set since: nothing shown
    clock.advance(2000);
    expect(shown).toHaveLength(2);
    // an interval long past: shown at once
    p.set(4);
    expect(shown.at(-1)).toEqual([2500, 4]);
  });

  it('never shows two values closer than the interval under a stream of sets', () => {
    const clock = drivenClock();
    const at: number[] = [];
    let last = -1;
    const p = paced(
      (v: number) => {
        at.push(clock.now());
        last = v;
      },
      500,
      clock,
    );
    for (let k = 0; k < 400; k++) {
      p.set(k);
      clock.advance(7);
    }
    clock.advance(500);
    // the sets span 0–2793 ms: a show each 500 ms, the last set's at the end of its interval
    expect(at).toEqual([0, 500, 1000, 1500, 2000, 2500, 3000]);
    expect(last).toBe(399);
  });

  it('shows a value set with now() at once and drops the one waiting', () => {
    const clock = drivenClock();
    const shown: number[] = [];
    const p = paced((v: number) => shown.push(v), 500, clock);
    p.set(1);
    clock.advance(100);
    p.set(2);
    p.now(9);
    clock.advance(1000);
    expect(shown).toEqual([1, 9]);
    // the interval restarts at now(): a set right after it waits
    p.set(10);
    expect(shown).toEqual([1, 9, 10]);
    p.set(11);
    clock.advance(499);
    expect(shown).toEqual([1, 9, 10]);
    clock.advance(1);
    expect(shown).toEqual([1, 9, 10, 11]);
  });
});
