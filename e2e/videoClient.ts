import type { Page } from '@playwright/test';
import { ALL_FORMATS, BufferSource, EncodedPacketSink, Input } from 'mediabunny';
import type { VideoRequestOptions, VideoResult } from '../src/export/renderApi.ts';

/**
 * Helpers for the video specs: export through `render.html`, read the file back with mediabunny's demuxer
 * (in Node), decode frames with the browser's VideoDecoder, compare images.
 */

export function exportVideo(page: Page, doc: unknown, opts: VideoRequestOptions = {}): Promise<VideoResult> {
  return page.evaluate(({ d, o }) => window.chaosRender!.video(d, o), { d: JSON.stringify(doc), o: opts });
}

/** The file of a successful export, or a thrown error with the export's message. */
export function videoBytes(result: VideoResult): Uint8Array {
  if (!result.ok) throw new Error(result.error);
  return new Uint8Array(Buffer.from(result.base64, 'base64'));
}

export interface ReadBack {
  width: number;
  height: number;
  duration: number;
  packets: { type: 'key' | 'delta'; timestamp: number; duration: number; data: string }[];
  config: { codec: string; codedWidth?: number; codedHeight?: number; description?: string };
}

export async function demux(bytes: Uint8Array): Promise<ReadBack> {
  const input = new Input({ source: new BufferSource(bytes), formats: ALL_FORMATS });
  const track = await input.getPrimaryVideoTrack();
  if (!track) throw new Error('no video track');
  const packets: ReadBack['packets'] = [];
  for await (const p of new EncodedPacketSink(track).packets()) {
    packets.push({
      type: p.type,
      timestamp: p.timestamp,
      duration: p.duration,
      data: Buffer.from(p.data).toString('base64'),
    });
  }
  const config = (await track.getDecoderConfig())!;
  const description = config.description
    ? Buffer.from(
        ArrayBuffer.isView(config.description)
          ? new Uint8Array(
              config.description.buffer,
              config.description.byteOffset,
              config.description.byteLength,
            )
          : new Uint8Array(config.description),
      ).toString('base64')
    : undefined;
  return {
    width: track.displayWidth,
    height: track.displayHeight,
    duration: await track.computeDuration(),
    packets,
    config: {
      codec: config.codec,
      codedWidth: config.codedWidth,
      codedHeight: config.codedHeight,
      ...(description ? { description } : {}),
    },
  };
}

/** Decodes every packet with the browser's VideoDecoder; returns the first and last frames as RGBA base64. */
export function decodeEnds(page: Page, clip: ReadBack): Promise<string[]> {
  return decodeFrames(page, clip, [0, -1]);
}

/**
 * Decodes every packet with the browser's VideoDecoder; returns the frames at `which` (in presentation order,
 * a negative index counting from the end) as RGBA base64.
 */
export function decodeFrames(page: Page, clip: ReadBack, which: readonly number[]): Promise<string[]> {
  return page.evaluate(
    async ({ clip: { config, packets }, which }) => {
      const bytes = (b64: string) => Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const frames: VideoFrame[] = [];
      let failure: unknown;
      const decoder = new VideoDecoder({ output: (f) => frames.push(f), error: (e) => (failure = e) });
      const { description, ...rest } = config;
      decoder.configure({ ...rest, ...(description ? { description: bytes(description) } : {}) });
      for (const p of packets) {
        decoder.decode(
          new EncodedVideoChunk({
            type: p.type,
            timestamp: Math.round(p.timestamp * 1e6),
            duration: Math.round(p.duration * 1e6),
            data: bytes(p.data),
          }),
        );
      }
      await decoder.flush();
      decoder.close();
      if (failure) throw failure;
      frames.sort((a, b) => a.timestamp - b.timestamp);
      const out: string[] = [];
      for (const frame of which.map((k) => frames.at(k)!)) {
        const canvas = new OffscreenCanvas(frame.displayWidth, frame.displayHeight);
        const context = canvas.getContext('2d')!;
        context.drawImage(frame, 0, 0);
        const data = context.getImageData(0, 0, canvas.width, canvas.height).data;
        let text = '';
        for (let k = 0; k < data.length; k += 0x8000)
          text += String.fromCharCode(...data.subarray(k, k + 0x8000));
        out.push(btoa(text));
      }
      for (const f of frames) f.close();
      return out;
    },
    { clip, which },
  );
}

/** Mean absolute difference over RGB, in 0–255 levels. */
export function meanDifference(a: Buffer, b: Buffer): number {
  let sum = 0;
  for (let k = 0; k < a.length; k += 4)
    sum += Math.abs(a[k]! - b[k]!) + Math.abs(a[k + 1]! - b[k + 1]!) + Math.abs(a[k + 2]! - b[k + 2]!);
  return sum / ((a.length / 4) * 3);
}

export function spread(rgba: Buffer): number {
  let min = 255;
  let max = 0;
  for (let k = 0; k < rgba.length; k += 4) {
    min = Math.min(min, rgba[k]!);
    max = Math.max(max, rgba[k]!);
  }
  return max - min;
}
