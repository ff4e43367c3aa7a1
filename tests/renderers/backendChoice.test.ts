import { describe, expect, it } from 'vitest';
import { autoBackend, autoMayPick, chooseBackend } from '../../src/renderers/dispatch.ts';

const f32 = { renderer: 'webgl2', precision: 'f32', deep: undefined } as const;
const df64 = { renderer: 'webgl2', precision: 'df64', deep: undefined } as const;
const drawing = { renderer: 'canvas2d', precision: 'f32', deep: undefined } as const;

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
    expect(chooseBackend('auto', df64, picked)).toEqual({
      backend: 'webgl2',
      reason: 'auto: webgl2, webgpu draws no df64 views',
    });
    expect(chooseBackend('auto', drawing, picked)).toEqual({ backend: 'canvas2d' });
  });

  it('a forced backend ignores the measurement; a forced webgpu that cannot draw the view is a message', () => {
    expect(chooseBackend('webgl2', f32, picked)).toEqual({ backend: 'webgl2' });
    expect(chooseBackend('webgpu', f32, autoBackend({ software: false, webgl2Ms: 1, webgpuMs: 9 }))).toEqual({
      backend: 'webgpu',
    });
    expect(chooseBackend('webgpu', df64)).toEqual({
      error: expect.stringMatching(/^webgpu draws float32 and perturbation views; this view needs df64/),
    });
  });

  it('asks for a measurement only where auto could pick WebGPU', () => {
    expect(autoMayPick('auto', f32)).toBe(true);
    expect(autoMayPick('auto', df64)).toBe(false);
    expect(autoMayPick('auto', drawing)).toBe(false);
    expect(autoMayPick('webgl2', f32)).toBe(false);
    expect(autoMayPick('webgpu', f32)).toBe(false);
  });
});
