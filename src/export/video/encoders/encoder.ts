import type { VideoConfig } from '../videoConfig.ts';

/** One video encoder behind one interface, so the orchestrator and the benchmark treat both paths alike. */
export interface FrameEncoder {
  readonly name: 'webcodecs' | 'ffmpeg';
  /** Encodes frame n from RGBA8 rows (top first); resolves when the encoder can take the next frame. */
  add(rgba: Uint8Array, frame: number): Promise<void>;
  /** Flushes and returns the file. */
  finish(onProgress?: (fraction: number) => void): Promise<Blob>;
  /** Stops at once and frees the encoder (idempotent). */
  cancel(): Promise<void>;
}

export type EncoderFactory = (config: VideoConfig) => Promise<FrameEncoder>;
