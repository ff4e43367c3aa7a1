import {
  BufferTarget,
  canEncodeVideo,
  Mp4OutputFormat,
  Output,
  VideoSample,
  VideoSampleSource,
  WebMOutputFormat,
} from 'mediabunny';
import type { VideoConfig } from '../videoConfig.ts';
import type { FrameEncoder } from './encoder.ts';

/**
 * The fast path: the browser's `VideoEncoder` (hardware where it has one) through mediabunny, which also
 * muxes the packets into MP4 (H.264) or WebM (VP9). GIF has no WebCodecs encoder.
 */
const CODECS = { h264: 'avc', vp9: 'vp9' } as const;

export async function webCodecsSupports(config: VideoConfig): Promise<boolean> {
  if (config.codec === 'gif' || typeof VideoEncoder === 'undefined') return false;
  return canEncodeVideo(CODECS[config.codec], {
    width: config.width,
    height: config.height,
    bitrate: config.bitrate,
    frameRate: config.fps,
  });
}

export async function createWebCodecsEncoder(config: VideoConfig): Promise<FrameEncoder> {
  if (config.codec === 'gif') throw new Error('WebCodecs has no GIF encoder');
  const output = new Output({
    format:
      config.format === 'webm' ? new WebMOutputFormat() : new Mp4OutputFormat({ fastStart: 'in-memory' }),
    target: new BufferTarget(),
  });
  const source = new VideoSampleSource({
    codec: CODECS[config.codec],
    bitrate: config.bitrate,
    keyFrameInterval: 2,
  });
  output.addVideoTrack(source, { frameRate: config.fps });
  await output.start();
  let cancelled = false;
  return {
    name: 'webcodecs',
    async add(rgba, frame) {
      const sample = new VideoSample(rgba, {
        format: 'RGBA',
        codedWidth: config.width,
        codedHeight: config.height,
        timestamp: frame / config.fps,
        duration: 1 / config.fps,
      });
      try {
        await source.add(sample);
      } finally {
        sample.close();
      }
    },
    async finish(onProgress) {
      await output.finalize();
      onProgress?.(1);
      const buffer = output.target.buffer;
      if (!buffer) throw new Error('the MP4 muxer produced no file');
      return new Blob([buffer], { type: await output.getMimeType() });
    },
    async cancel() {
      if (cancelled) return;
      cancelled = true;
      if (output.state !== 'finalized' && output.state !== 'canceled') await output.cancel();
    },
  };
}
