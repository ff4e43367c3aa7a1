import { FFFSType, FFmpeg } from '@ffmpeg/ffmpeg';
import { MIME_TYPES, type VideoConfig } from '../videoConfig.ts';
import type { FrameEncoder } from './encoder.ts';

/**
 * The fallback and the GIF/WebM path: ffmpeg.wasm (single-thread core, so no cross-origin isolation is
 * needed). The core (~32 MB) is served by the app from `/ffmpeg/` and fetched only when this module runs.
 * Frames are kept as Blob parts (the browser may page them out of the JS heap) and handed to ffmpeg through
 * WORKERFS, which reads the Blob lazily instead of copying the whole clip into wasm memory.
 */
const CORE_DIR = `${import.meta.env.BASE_URL}ffmpeg/`;

function codecArgs(config: VideoConfig): string[] {
  const bitrate = String(config.bitrate);
  if (config.codec === 'h264') {
    return [
      '-c:v',
      'libx264',
      '-preset',
      'veryfast',
      '-b:v',
      bitrate,
      '-pix_fmt',
      'yuv420p',
      '-movflags',
      '+faststart',
    ];
  }
  if (config.codec === 'vp9') {
    return [
      '-c:v',
      'libvpx-vp9',
      '-b:v',
      bitrate,
      '-deadline',
      'realtime',
      '-cpu-used',
      '8',
      '-pix_fmt',
      'yuv420p',
    ];
  }
  // One palette for the whole clip, computed from its own frames.
  return ['-filter_complex', 'split[a][b];[a]palettegen[p];[b][p]paletteuse', '-loop', '0'];
}

export async function createFfmpegEncoder(config: VideoConfig): Promise<FrameEncoder> {
  const ffmpeg = new FFmpeg();
  const log: string[] = [];
  ffmpeg.on('log', ({ message }) => {
    log.push(message);
    if (log.length > 40) log.shift();
  });
  const base = new URL(CORE_DIR, location.href).href;
  await ffmpeg.load({ coreURL: `${base}ffmpeg-core.js`, wasmURL: `${base}ffmpeg-core.wasm` });
  const parts: Blob[] = [];
  const frameBytes = config.width * config.height * 4;
  let terminated = false;
  const free = () => {
    if (terminated) return;
    terminated = true;
    ffmpeg.terminate();
    parts.length = 0;
  };
  return {
    name: 'ffmpeg',
    async add(rgba, frame) {
      if (rgba.byteLength !== frameBytes)
        throw new Error(`frame ${frame}: expected ${frameBytes} bytes, got ${rgba.byteLength}`);
      parts.push(new Blob([rgba as Uint8Array<ArrayBuffer>]));
    },
    async finish(onProgress) {
      const out = `/out.${config.format}`;
      try {
        await ffmpeg.createDir('/frames');
        await ffmpeg.mount(
          FFFSType.WORKERFS,
          { blobs: [{ name: 'clip.rgba', data: new Blob(parts) }] },
          '/frames',
        );
        parts.length = 0;
        const progress = ({ progress }: { progress: number }) =>
          onProgress?.(Math.min(Math.max(progress, 0), 1));
        ffmpeg.on('progress', progress);
        const code = await ffmpeg.exec([
          ...['-f', 'rawvideo', '-pix_fmt', 'rgba', '-s', `${config.width}x${config.height}`],
          ...['-framerate', String(config.fps), '-i', '/frames/clip.rgba'],
          ...codecArgs(config),
          ...['-r', String(config.fps), out],
        ]);
        ffmpeg.off('progress', progress);
        if (code !== 0) throw new Error(`ffmpeg failed (exit ${code}): ${log.slice(-4).join(' | ')}`);
        const data = await ffmpeg.readFile(out);
        if (typeof data === 'string') throw new Error('ffmpeg returned text instead of the video');
        onProgress?.(1);
        return new Blob([data as Uint8Array<ArrayBuffer>], { type: MIME_TYPES[config.format] });
      } finally {
        free();
      }
    },
    async cancel() {
      free();
    },
  };
}
