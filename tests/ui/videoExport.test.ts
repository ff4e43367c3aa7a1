import { describe, expect, it } from 'vitest';
import { progressText, timeLeft } from '../../src/ui/videoExport.ts';

describe('video export progress text', () => {
  it('says the time left in seconds, then minutes, and nothing before a frame was timed', () => {
    expect(timeLeft(undefined)).toBe('');
    expect(timeLeft(Number.NaN)).toBe('');
    expect(timeLeft(0)).toBe('0 s left');
    expect(timeLeft(2100)).toBe('3 s left');
    expect(timeLeft(80_000)).toBe('1 min 20 s left');
  });

  it('shows the frame count while rendering and the stage while encoding', () => {
    expect(progressText({ stage: 'rendering', frame: 3, frames: 11, etaMs: 4000 })).toBe(
      'frame 3 / 11 · 4 s left',
    );
    expect(progressText({ stage: 'rendering', frame: 1, frames: 11, etaMs: undefined })).toBe('frame 1 / 11');
    expect(progressText({ stage: 'encoding', frame: 11, frames: 11, etaMs: 0 })).toBe('encoding · 0 s left');
  });
});
