import type { ChaosDocument, Keyframe } from '../schema.ts';
import { interpolateKeyframes } from './keyframes.ts';

/**
 * The animation's clock (the paper's video settings): keyframes are `framesPerKeyframe` frames apart at
 * `fps`, the first frame is the first keyframe and the last frame the last keyframe. A one-keyframe
 * document is a one-frame animation.
 */
export interface Timeline {
  readonly frames: number;
  readonly fps: number;
  readonly framesPerKeyframe: number;
  readonly keyframes: number;
  /** seconds: every frame lasts 1 / fps */
  readonly duration: number;
}

export function timeline(doc: ChaosDocument): Timeline {
  const { fps, framesPerKeyframe } = doc.settings;
  const keyframes = doc.keyframes.length;
  const frames = (keyframes - 1) * framesPerKeyframe + 1;
  return { frames, fps, framesPerKeyframe, keyframes, duration: frames / fps };
}

/** Fractional keyframe position (0 … keyframes − 1) at time t seconds, clamped to the animation. */
export function keyframePosition(doc: ChaosDocument, t: number): number {
  const { fps, framesPerKeyframe } = doc.settings;
  const position = Number.isFinite(t) ? (t * fps) / framesPerKeyframe : 0;
  return Math.min(Math.max(position, 0), doc.keyframes.length - 1);
}

/** The keyframe shown at time t: a pure function of the document, shared by preview and export. */
export function sample(doc: ChaosDocument, t: number): Keyframe {
  return interpolateKeyframes(doc.keyframes, keyframePosition(doc, t));
}

/** Frame n of the video (0-based); exact keyframes land on whole frames. */
export function sampleFrame(doc: ChaosDocument, frame: number): Keyframe {
  const last = timeline(doc).frames - 1;
  const n = Math.min(Math.max(Math.round(frame), 0), last);
  return interpolateKeyframes(doc.keyframes, n / doc.settings.framesPerKeyframe);
}
