import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../../src/document/document.ts';
import { videoConfig } from '../../../src/export/video/videoConfig.ts';

function parse(value: unknown) {
  return parseDocument(value);
}

describe('video settings', () => {
  it('default to H.264 MP4 at 8 Mbit/s and the document size', () => {
    const result = parse({ settings: { width: 640, height: 360 } });
    if (!result.ok) throw new Error(result.errors.join('; '));
    expect(videoConfig(result.doc)).toEqual({
      width: 640,
      height: 360,
      fps: 30,
      frames: 1,
      bitrate: 8_000_000,
      codec: 'h264',
      format: 'mp4',
    });
    expect(result.doc.settings).not.toHaveProperty('bitrate');
  });

  it('take codec, bitrate and resolution from the document; the format follows the codec', () => {
    const result = parse({
      settings: { codec: 'vp9', bitrate: 2_000_000, resolution: [320, 240], fps: 24 },
      keyframes: [{}, {}],
    });
    if (!result.ok) throw new Error(result.errors.join('; '));
    expect(videoConfig(result.doc)).toMatchObject({
      width: 320,
      height: 240,
      fps: 24,
      frames: 61,
      bitrate: 2_000_000,
      codec: 'vp9',
      format: 'webm',
    });
    expect(videoConfig(result.doc, { format: 'gif' })).toMatchObject({ codec: 'gif', format: 'gif' });
  });

  it('make odd sizes even (4:2:0 video)', () => {
    const result = parse({ settings: { width: 641, height: 361 } });
    if (!result.ok) throw new Error(result.errors.join('; '));
    expect(videoConfig(result.doc)).toMatchObject({ width: 640, height: 360 });
  });

  it('reject bad values with messages naming the field', () => {
    const bad = parse({ settings: { codec: 'mpeg2', bitrate: 5, resolution: [321, 240] } });
    expect(bad.ok).toBe(false);
    if (!bad.ok) {
      expect(bad.errors).toEqual(
        expect.arrayContaining([
          'settings.bitrate: expected an integer ≥ 10000',
          'settings.codec: expected one of "h264", "vp9", "gif"',
          'settings.resolution: expected even numbers (video frames are 4:2:0)',
        ]),
      );
    }
  });
});
