import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../../src/document/document.ts';
import type { ChaosDocument } from '../../../src/document/schema.ts';
import { keyframePosition, sample, sampleFrame, timeline } from '../../../src/document/animation/timeline.ts';

function doc(value: unknown): ChaosDocument {
  const parsed = parseDocument(value);
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return parsed.doc;
}

const three = doc({
  settings: { fps: 10, framesPerKeyframe: 10 },
  keyframes: [
    { shader: { type: 'smooth', offset: 0 } },
    { shader: { type: 'smooth', offset: 0.5 } },
    { shader: { type: 'smooth', offset: 1 } },
  ],
});

describe('timeline', () => {
  it('counts frames as the paper does: keyframes framesPerKeyframe apart, both ends included', () => {
    expect(timeline(three)).toEqual({
      frames: 21,
      fps: 10,
      framesPerKeyframe: 10,
      keyframes: 3,
      duration: 2.1,
    });
    expect(timeline(doc({})).frames).toBe(1);
  });

  it('sample(doc, t) is the keyframe at t seconds, clamped to the animation', () => {
    expect(keyframePosition(three, 0.5)).toBe(0.5);
    expect(keyframePosition(three, -1)).toBe(0);
    expect(keyframePosition(three, 99)).toBe(2);
    expect(keyframePosition(three, Number.NaN)).toBe(0);
    expect(sample(three, 1.5).shader.offset).toBeCloseTo(0.75, 14);
    expect(sample(three, 1)).toBe(three.keyframes[1]);
  });

  it('frames land on keyframes exactly and never beyond the last', () => {
    expect(sampleFrame(three, 0)).toBe(three.keyframes[0]);
    expect(sampleFrame(three, 10)).toBe(three.keyframes[1]);
    expect(sampleFrame(three, 20)).toBe(three.keyframes[2]);
    expect(sampleFrame(three, 25)).toBe(three.keyframes[2]);
    expect(sampleFrame(three, 5).shader.offset).toBeCloseTo(0.25, 14);
  });

  it('is pure: the same document and time give equal keyframes, and the document is untouched', () => {
    const before = JSON.stringify(three);
    expect(sample(three, 0.73)).toEqual(sample(three, 0.73));
    expect(JSON.stringify(three)).toBe(before);
  });
});
