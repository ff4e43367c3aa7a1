import type { ChaosDocument, VideoCodecId } from '../../document/schema.ts';
import { timeline } from '../../document/animation/timeline.ts';

/** What a video export produces: the document's video settings with their defaults filled in. */
export const VIDEO_FORMATS = ['mp4', 'webm', 'gif'] as const;
export type VideoFormat = (typeof VIDEO_FORMATS)[number];

export const VIDEO_DEFAULTS = { bitrate: 8_000_000, codec: 'h264' } as const satisfies {
  bitrate: number;
  codec: VideoCodecId;
};

const FORMAT_OF: Record<VideoCodecId, VideoFormat> = { h264: 'mp4', vp9: 'webm', gif: 'gif' };
const CODEC_OF: Record<VideoFormat, VideoCodecId> = { mp4: 'h264', webm: 'vp9', gif: 'gif' };
export const MIME_TYPES: Record<VideoFormat, string> = {
  mp4: 'video/mp4',
  webm: 'video/webm',
  gif: 'image/gif',
};

export interface VideoConfig {
  readonly width: number;
  readonly height: number;
  readonly fps: number;
  readonly frames: number;
  readonly bitrate: number;
  readonly codec: VideoCodecId;
  readonly format: VideoFormat;
}

export interface VideoOverrides {
  readonly format?: VideoFormat;
  readonly width?: number;
  readonly height?: number;
}

/** 4:2:0 video needs even sides: an odd one loses its last column or row. */
const even = (n: number) => Math.max(2, n - (n % 2));

export function videoConfig(doc: ChaosDocument, overrides: VideoOverrides = {}): VideoConfig {
  const s = doc.settings;
  const format = overrides.format ?? FORMAT_OF[s.codec ?? VIDEO_DEFAULTS.codec];
  const [w, h] = s.resolution ?? [s.width, s.height];
  return {
    width: even(overrides.width ?? w),
    height: even(overrides.height ?? h),
    fps: s.fps,
    frames: timeline(doc).frames,
    bitrate: s.bitrate ?? VIDEO_DEFAULTS.bitrate,
    codec: CODEC_OF[format],
    format,
  };
}
