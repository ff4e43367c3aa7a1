import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../../src/document/document.ts';
import { drawFirstFrame, drawsFirstFrame, uniformSetting } from '../../../src/renderers/webgl2/firstFrame.ts';
import { sceneProgram } from '../../../src/renderers/webgl2/sceneProgram.ts';
import { awaitsDevice, keyframeScene } from '../../../src/scene/sceneSpec.ts';
import { SEAHORSE } from '../../support/referenceCases.ts';

// GL enums (WebGL2RenderingContext is a browser global)
const FLOAT = 0x1406;
const FLOAT_VEC2 = 0x8b50;
const FLOAT_VEC3 = 0x8b51;
const INT = 0x1404;
const BOOL = 0x8b56;
const UNSIGNED_INT = 0x1405;
const FLOAT_MAT2 = 0x8b5a;
const SAMPLER_2D = 0x8b5e;

function scene(keyframe: Record<string, unknown>, size = { width: 64, height: 36 }) {
  const parsed = parseDocument({ keyframes: [keyframe] });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return keyframeScene(parsed.doc.keyframes[0]!, size);
}

/**
 * Enough of a WebGL2 context for `drawFirstFrame` outside a browser: programs link, fences have passed, and
 * each draw records the canvas's visibility at that moment.
 */
function fakeContext(canvas: { width: number; height: number; style: { visibility: string } }) {
  const enums: Record<string, number> = {
    LINK_STATUS: 0x8b82,
    ACTIVE_UNIFORMS: 0x8b86,
    TIMEOUT_EXPIRED: 0x911b,
    ALREADY_SIGNALED: 0x911a,
  };
  const draws: string[] = [];
  // the order of draws and fence waits
  const events: ('draw' | 'wait')[] = [];
  const methods: Record<string, (...args: unknown[]) => unknown> = {
    getExtension: () => null,
    isContextLost: () => false,
    getProgramParameter: (_program, name) => (name === enums.LINK_STATUS ? true : 0),
    clientWaitSync: () => (events.push('wait'), enums.ALREADY_SIGNALED),
    drawArrays: () => (events.push('draw'), draws.push(canvas.style.visibility)),
  };
  const member = (key: string | symbol): unknown => {
    if (key === 'canvas') return canvas;
    if (typeof key !== 'string') return undefined;
    if (/^[A-Z0-9_]+$/.test(key)) return enums[key] ?? 0;
    return methods[key] ?? (() => ({}));
  };
  const gl = new Proxy({}, { get: (_target, key) => member(key) }) as WebGL2RenderingContext;
  return { gl, draws, events };
}

describe('drawFirstFrame', () => {
  it('draws a quick frame out of sight in one batch and shows it whole; a long one tile by tile, in sight', async () => {
    for (const [spec, hidden] of [
      // the default scene in a 1280×720 window: four tiles
      [scene({}, { width: 1280, height: 720 }), true],
      [scene({ fractal: { type: 'mandelbrot', iterations: 1_000_000 } }, { width: 640, height: 360 }), false],
    ] as const) {
      const canvas = { width: 0, height: 0, style: { visibility: '' } };
      const { gl, draws, events } = fakeContext(canvas);
      const stats = await drawFirstFrame(gl, spec);
      expect(stats).toMatchObject({ tiles: draws.length });
      expect(draws.length > 4).toBe(!hidden);
      if (hidden) expect(draws.length).toBe(4);
      expect(new Set(draws)).toEqual(new Set([hidden ? 'hidden' : '']));
      expect(canvas.style.visibility).toBe('');
      // out of sight, every tile is submitted before the first wait; in sight, two are in flight at most
      const firstWait = events.indexOf('wait');
      expect(firstWait).toBe(hidden ? draws.length : 2);
      expect([canvas.width, canvas.height]).toEqual([spec.width, spec.height]);
    }
  });
});

describe('uniformSetting', () => {
  it('uploads numbers and vectors as floats', () => {
    expect(uniformSetting(FLOAT, 2.5)).toEqual({ kind: 'float', size: 1, data: new Float32Array([2.5]) });
    expect(uniformSetting(FLOAT_VEC2, [-0.5, 0.25])).toEqual({
      kind: 'float',
      size: 2,
      data: new Float32Array([-0.5, 0.25]),
    });
  });

  it('flattens arrays of vectors (a root list)', () => {
    const s = uniformSetting(FLOAT_VEC2, [
      [1, 0],
      [-0.5, 0.866],
    ]);
    expect(s).toEqual({ kind: 'float', size: 2, data: new Float32Array([1, 0, -0.5, 0.866]) });
    expect(uniformSetting(FLOAT_VEC3, [1, 2, 3, 4, 5, 6])?.data).toHaveLength(6);
  });

  it('uploads ints truncated and booleans as 0/1, as three.js does', () => {
    expect(uniformSetting(INT, 1000)).toEqual({ kind: 'int', size: 1, data: new Int32Array([1000]) });
    expect(uniformSetting(INT, -2.7)?.data).toEqual(new Int32Array([-2]));
    expect(uniformSetting(BOOL, true)?.data).toEqual(new Int32Array([1]));
    expect(uniformSetting(INT, false)?.data).toEqual(new Int32Array([0]));
    expect(uniformSetting(UNSIGNED_INT, 7)).toEqual({ kind: 'uint', data: new Uint32Array([7]) });
  });

  it('uploads matrices column by column and leaves samplers to three.js', () => {
    expect(uniformSetting(FLOAT_MAT2, [1, 2, 3, 4])).toEqual({
      kind: 'matrix',
      size: 2,
      data: new Float32Array([1, 2, 3, 4]),
    });
    expect(uniformSetting(SAMPLER_2D, 0)).toBeUndefined();
  });
});

describe('drawsFirstFrame', () => {
  it('draws the default scene, whose program is the one the three.js renderer compiles', () => {
    const spec = scene({});
    expect(drawsFirstFrame(spec)).toBe(true);
    const program = sceneProgram(spec, 'color');
    expect(program.chunks).toContain('fractal/mandelbrot');
    expect(program.source).toContain('void main()');
    for (const name of Object.keys(program.uniforms)) expect(program.source).toContain(name);
  });

  it('leaves a view past float32 to the renderer, which knows the device its precision depends on', () => {
    // df64 on a hardware GPU, double deltas on SwiftShader: not the first frame's to guess
    const df64Range = scene({
      render: { method: 'complexPlot', center: [...SEAHORSE], scale: '1e-5' },
    });
    expect(df64Range.precision).toBe('df64');
    expect(awaitsDevice(df64Range)).toBe(true);
    expect(drawsFirstFrame(df64Range)).toBe(false);
    expect(awaitsDevice(scene({}))).toBe(false);
  });

  it('leaves scenes without a single GPU pass to their renderers', () => {
    expect(drawsFirstFrame(scene({ fractal: { type: 'koch' } }))).toBe(false);
    expect(
      drawsFirstFrame(scene({ render: { method: 'complexPlot', center: ['-1.7', '0'], scale: '1e-30' } })),
    ).toBe(false);
  });
});
