import { describe, expect, it } from 'vitest';
import type { Df64Check } from '../../src/renderers/df64Check.ts';
import { autoBackend, autoMayPick, chooseBackend, df64CheckWanted } from '../../src/renderers/dispatch.ts';
import { parseDocument } from '../../src/document/document.ts';
import { keyframeScene } from '../../src/scene/sceneSpec.ts';

const f32 = { renderer: 'webgl2', precision: 'f32', deep: undefined } as const;
const df64 = { renderer: 'webgl2', precision: 'df64', deep: undefined } as const;
const drawing = { renderer: 'canvas2d', precision: 'f32', deep: undefined } as const;
const passed: Df64Check = { passed: true };
const failed: Df64Check = { passed: false, failed: 'twoProd', detail: 'case 2: got (1, 0), exact (1, 2e-9)' };

describe('auto’s backend from the device’s measurement', () => {
  it('picks WebGPU only where it measured clearly faster, and says by how much', () => {
    expect(autoBackend({ software: false, webgl2Ms: 10, webgpuMs: 7 })).toEqual({
      backend: 'webgpu',
      reason: 'auto: webgpu, measured 0.70× webgl2',
    });
    expect(autoBackend({ software: false, webgl2Ms: 10, webgpuMs: 8 }).backend).toBe('webgpu');
    expect(autoBackend({ software: false, webgl2Ms: 10, webgpuMs: 9 })).toEqual({
      backend: 'webgl2',
      reason: 'auto: webgl2, webgpu measured 0.90× webgl2',
    });
    expect(autoBackend({ software: false, webgl2Ms: 10, webgpuMs: 25 }).reason).toBe(
      'auto: webgl2, webgpu measured 2.50× webgl2',
    );
  });

  it('never picks WebGPU on a software rasterizer, and says so', () => {
    expect(autoBackend({ software: true })).toEqual({
      backend: 'webgl2',
      reason: 'auto: webgl2, software rasterizer',
    });
  });

  it('falls back to WebGL2 without an adapter or before a measurement', () => {
    expect(autoBackend({ software: false, webgl2Ms: 10, webgpuMs: undefined })).toEqual({
      backend: 'webgl2',
      reason: 'auto: webgl2, no WebGPU adapter',
    });
    expect(autoBackend(undefined)).toEqual({ backend: 'webgl2', reason: 'auto: webgl2, not measured yet' });
    // a probe too fast to time stays finite
    expect(autoBackend({ software: false, webgl2Ms: 0, webgpuMs: 0 }).backend).toBe('webgpu');
  });
});

describe('the backend a scene gets', () => {
  const picked = autoBackend({ software: false, webgl2Ms: 10, webgpuMs: 5 });

  it('auto: the measured choice where WebGPU draws the scene, else WebGL2 with the reason', () => {
    expect(chooseBackend('auto', f32, picked)).toEqual(picked);
    expect(chooseBackend('auto', f32)).toEqual(autoBackend(undefined));
    expect(chooseBackend('auto', drawing, picked)).toEqual({ backend: 'canvas2d' });
  });

  it('a forced backend ignores the measurement; a forced webgpu that cannot draw the view is a message', () => {
    expect(chooseBackend('webgl2', f32, picked)).toEqual({ backend: 'webgl2' });
    expect(chooseBackend('webgpu', f32, autoBackend({ software: false, webgl2Ms: 1, webgpuMs: 9 }))).toEqual({
      backend: 'webgpu',
    });
  });

  it('df64 on WebGPU: drawn where the self-test passed, a message naming the operation where it failed', () => {
    expect(chooseBackend('webgpu', df64, undefined, passed)).toEqual({ backend: 'webgpu' });
    expect(chooseBackend('webgpu', df64, picked, failed)).toEqual({
      error:
        'webgpu failed its df64 self-test on this adapter: twoProd was not exact (case 2: got (1, 0), exact ' +
        '(1, 2e-9)), so its compiler does not keep float-float arithmetic; use backend webgl2 or auto, or ' +
        'precision f32 or perturbation',
    });
    // not run yet: the renderer runs the self-test itself before the first df64 frame
    expect(chooseBackend('webgpu', df64)).toEqual({ backend: 'webgpu' });
    // the verdict is about df64 programs only: a float32 view on the same adapter draws
    expect(chooseBackend('webgpu', f32, undefined, failed)).toEqual({ backend: 'webgpu' });
    expect(chooseBackend('webgl2', df64, picked, passed)).toEqual({ backend: 'webgl2' });
  });

  it('auto gives WebGPU a df64 view only where it measured faster and the self-test passed', () => {
    expect(chooseBackend('auto', df64, picked, passed)).toEqual({
      backend: 'webgpu',
      reason: 'auto: webgpu, measured 0.50× webgl2, df64 self-test passed',
    });
    expect(chooseBackend('auto', df64, picked, failed)).toEqual({
      backend: 'webgl2',
      reason: 'auto: webgl2, webgpu failed its df64 self-test (twoProd)',
    });
    expect(chooseBackend('auto', df64, picked)).toEqual({
      backend: 'webgl2',
      reason: 'auto: webgl2, the df64 self-test of webgpu has not run',
    });
    // a passed test does not outweigh the measurement
    const slower = autoBackend({ software: false, webgl2Ms: 10, webgpuMs: 9 });
    expect(chooseBackend('auto', df64, slower, passed)).toEqual(slower);
    expect(chooseBackend('auto', df64, autoBackend({ software: true }), passed)).toEqual({
      backend: 'webgl2',
      reason: 'auto: webgl2, software rasterizer',
    });
  });

  it('asks for the self-test only for a df64 view WebGPU is asked for or would be given', () => {
    expect(df64CheckWanted('webgpu', df64, undefined)).toBe(true);
    expect(df64CheckWanted('auto', df64, picked)).toBe(true);
    expect(df64CheckWanted('auto', df64, autoBackend({ software: true }))).toBe(false);
    expect(df64CheckWanted('auto', df64, undefined)).toBe(false);
    expect(df64CheckWanted('webgl2', df64, picked)).toBe(false);
    for (const requested of ['auto', 'webgpu', 'webgl2'] as const) {
      expect(df64CheckWanted(requested, f32, picked)).toBe(false);
      expect(df64CheckWanted(requested, { ...df64, renderer: 'canvas2d' }, picked)).toBe(false);
    }
  });

  it('asks for a measurement only where auto could pick WebGPU', () => {
    expect(autoMayPick('auto', f32)).toBe(true);
    expect(autoMayPick('auto', df64)).toBe(true);
    expect(autoMayPick('auto', drawing)).toBe(false);
    expect(autoMayPick('webgl2', f32)).toBe(false);
    expect(autoMayPick('webgpu', f32)).toBe(false);
  });
});

describe('a program a generator writes', () => {
  const scene = (precision: 'f32' | 'df64') => {
    const parsed = parseDocument({
      keyframes: [
        {
          fractal: { type: 'formula', formula: '(abs(re(z)) + i*abs(im(z)))^2 + c', iterations: 200 },
          render: { center: ['-1.75', '-0.03'], scale: '1e-6', precision },
        },
      ],
    });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    return keyframeScene(parsed.doc.keyframes[0]!, { width: 64, height: 36 });
  };

  it('is drawn by WebGPU like a built-in one: its df64 program behind the self-test, its float32 one as measured', () => {
    const spec = scene('df64');
    expect(spec.precision).toBe('df64');
    expect(spec.program?.raw.some((p) => p.chunks.includes('fractal/formulaDf64'))).toBe(true);
    expect(chooseBackend('webgpu', spec, undefined, passed)).toEqual({ backend: 'webgpu' });
    expect(chooseBackend('webgpu', spec, undefined, failed)).toEqual({
      error: expect.stringMatching(/twoProd/),
    });
    const faster = { backend: 'webgpu', reason: 'auto: webgpu, measured 0.50× webgl2' } as const;
    expect(chooseBackend('auto', spec, faster, passed)).toEqual({
      backend: 'webgpu',
      reason: 'auto: webgpu, measured 0.50× webgl2, df64 self-test passed',
    });
    expect(df64CheckWanted('webgpu', spec, undefined)).toBe(true);
    expect(chooseBackend('webgpu', scene('f32'))).toEqual({ backend: 'webgpu' });
    expect(chooseBackend('auto', scene('f32'), faster)).toEqual(faster);
  });
});
