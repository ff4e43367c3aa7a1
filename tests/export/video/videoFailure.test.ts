import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../../src/document/document.ts';
import type { FrameEncoder } from '../../../src/export/video/encoders/encoder.ts';
import { exportVideoWithStats } from '../../../src/export/video/exportVideo.ts';
import { describeVideoFailure } from '../../../src/export/video/videoFailure.ts';
import { ContextLostError } from '../../../src/renderers/renderer.ts';

const parsed = parseDocument({
  settings: { width: 8, height: 6, fps: 10, framesPerKeyframe: 4 },
  keyframes: [{}, {}],
});
if (!parsed.ok) throw new Error(parsed.errors.join('; '));
const doc = parsed.doc;

const encoder = (failAt?: number): FrameEncoder => ({
  name: 'webcodecs',
  async add(_rgba, frame) {
    if (frame === failAt) throw new Error('EncodingError: VideoEncoder closed (internal 0x2a)');
  },
  async finish() {
    return new Blob(['clip']);
  },
  async cancel() {},
});

/** The message a failed export gives its user. */
async function failure(renderFailsAt: number | undefined, encodeFailsAt?: number): Promise<string> {
  try {
    await exportVideoWithStats(doc, {
      frameRenderer: () => ({
        async render(frame) {
          if (frame === renderFailsAt) throw new ContextLostError();
          return new Uint8Array(8 * 6 * 4);
        },
        dispose() {},
      }),
      encoderFactory: async () => encoder(encodeFailsAt),
    });
  } catch (error) {
    return describeVideoFailure(error);
  }
  throw new Error('the export did not fail');
}

describe('a failed video export says which stage and frame failed, and what to do', () => {
  it('a frame that fails to render: its number and the render failure in words', async () => {
    const message = await failure(2);
    expect(message).toMatch(
      /^The video export stopped at frame 3\. The render stopped: the GPU context was lost/,
    );
    expect(message).not.toMatch(/ContextLostError/);
  });

  it("an encoder failure: the frame and advice, never the encoder's own text", async () => {
    const message = await failure(undefined, 1);
    expect(message).toMatch(/^The video export stopped at frame 2: the encoder failed .*smaller size/);
    expect(message).not.toMatch(/0x2a|VideoEncoder/);
  });

  it('an encoder that fails to open is the encode stage of the first frame', async () => {
    await expect(
      exportVideoWithStats(doc, {
        frameRenderer: () => ({ render: async () => new Uint8Array(192), dispose() {} }),
        encoderFactory: async () => {
          throw new Error('ffmpeg core failed to instantiate');
        },
      }).catch((error: unknown) => describeVideoFailure(error)),
    ).resolves.toMatch(/^The video export stopped at frame 1: the encoder failed/);
  });

  it('an error from outside the export is not shown raw either', () => {
    expect(describeVideoFailure(new TypeError('x is undefined'))).toMatch(/does not recognise/);
  });
});
