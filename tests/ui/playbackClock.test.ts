import { describe, expect, it } from 'vitest';
import { PlaybackClock } from '../../src/ui/playbackClock.ts';
import { parseDocument } from '../../src/document/document.ts';
import { previewSize } from '../../src/ui/playback.ts';

describe('playback clock', () => {
  it('advances with wall time while playing and holds while paused', () => {
    const clock = new PlaybackClock(2);
    expect(clock.time(0)).toBe(0);
    clock.play(1000);
    expect(clock.time(1500)).toBeCloseTo(0.5, 12);
    clock.pause(1500);
    expect(clock.time(9000)).toBeCloseTo(0.5, 12);
    clock.play(10_000);
    expect(clock.time(10_250)).toBeCloseTo(0.75, 12);
  });

  it('stops at the end and starts over when played again', () => {
    const clock = new PlaybackClock(1);
    clock.play(0);
    expect(clock.tick(500)).toEqual({ time: 0.5, ended: false });
    expect(clock.tick(5000)).toEqual({ time: 1, ended: true });
    expect(clock.playing).toBe(false);
    clock.play(6000);
    expect(clock.time(6000)).toBe(0);
  });

  it('scrubs within the animation, also while playing', () => {
    const clock = new PlaybackClock(3);
    clock.seek(7, 0);
    expect(clock.time(0)).toBe(3);
    clock.seek(Number.NaN, 0);
    expect(clock.time(0)).toBe(0);
    clock.play(0);
    clock.seek(1, 100);
    expect(clock.time(600)).toBeCloseTo(1.5, 12);
  });

  it('previews at reduced resolution: half size, at most 640 wide', () => {
    const doc = (width: number, height: number) => {
      const parsed = parseDocument({ settings: { width, height } });
      if (!parsed.ok) throw new Error(parsed.errors.join('; '));
      return parsed.doc;
    };
    expect(previewSize(doc(640, 360))).toEqual({ width: 320, height: 180 });
    expect(previewSize(doc(3840, 2160))).toEqual({ width: 640, height: 360 });
    expect(previewSize(doc(400, 300), 1)).toEqual({ width: 400, height: 300 });
  });
});
