import { describe, expect, it } from 'vitest';
import { prepareRender } from '../../src/export/prepare.ts';

const doc = {
  settings: { width: 320, height: 180 },
  keyframes: [
    { fractal: { type: 'mandelbrot', iterations: 100 } },
    {
      fractal: { type: 'julia', iterations: 50 },
      render: { method: 'complexPlot', scale: '1e-9', center: ['0.3', '0'] },
    },
  ],
};

function error(input: unknown, opts?: Parameters<typeof prepareRender>[1]): string {
  const result = prepareRender(input, opts);
  if (result.ok) throw new Error('expected a failure');
  return result.error;
}

describe('prepareRender', () => {
  it('takes the size from the document and the first keyframe by default', () => {
    const result = prepareRender(doc);
    expect(result.ok).toBe(true);
    if (!result.ok) return;
    expect([result.spec.width, result.spec.height]).toEqual([320, 180]);
    expect(result.spec.fractal.id).toBe('mandelbrot');
    expect(result.backend).toBe('webgl2');
    expect(result.spec.precision).toBe('f32');
  });

  it('accepts JSON text as well as an object', () => {
    const result = prepareRender(JSON.stringify(doc), { keyframe: 1 });
    expect(result.ok && result.spec.fractal.id).toBe('julia');
  });

  it('applies size, precision and backend overrides through the document schema', () => {
    const result = prepareRender(doc, { width: 64, height: 48, precision: 'f32', backend: 'webgl2' });
    expect(result.ok).toBe(true);
    if (!result.ok) return;
    expect([result.spec.width, result.spec.height]).toEqual([64, 48]);
    expect(result.doc.settings.backend).toBe('webgl2');
    expect(result.doc.keyframes[0]!.render.precision).toBe('f32');
    // The original document is not modified.
    expect(doc.settings.width).toBe(320);
  });

  it('passes the float32 limit notice through', () => {
    // Forced to float32 at a view deeper than float32 resolves ('auto' would choose a deeper precision).
    const result = prepareRender(doc, { keyframe: 1, precision: 'f32' });
    expect(result.ok && result.notices.some((n) => n.includes('float32'))).toBe(true);
  });

  it('gives a forced webgpu the WebGPU backend for a float32 complex plot, auto and webgl2 WebGL2', () => {
    const forced = prepareRender(doc, { backend: 'webgpu' });
    expect(forced.ok && forced.backend).toBe('webgpu');
    expect(forced.ok && forced.notices).toEqual([]);
    expect(prepareRender(doc, { backend: 'auto' })).toMatchObject({ ok: true, backend: 'webgl2' });
    expect(prepareRender(doc, { backend: 'webgl2' })).toMatchObject({ ok: true, backend: 'webgl2' });
  });

  it('refuses a forced webgpu for a view WebGPU does not draw, naming the way out, never falling back', () => {
    // a df64 view is WebGPU's where the adapter passed the df64 self-test, and refused where it failed
    const df64 = prepareRender(doc, { backend: 'webgpu', keyframe: 1 });
    expect(df64).toMatchObject({ ok: true, backend: 'webgpu', spec: { precision: 'df64' } });
    const failed = { passed: false, failed: 'twoSum', detail: 'case 1' } as const;
    const refused = prepareRender(
      doc,
      { backend: 'webgpu', keyframe: 1 },
      undefined,
      undefined,
      undefined,
      failed,
    );
    expect(refused).toEqual({
      ok: false,
      error:
        'settings.backend: webgpu failed its df64 self-test on this adapter: twoSum was not exact (case 1), so ' +
        'its compiler does not keep float-float arithmetic; use backend webgl2 or auto, or precision f32 or perturbation',
    });
    // a perturbation view is WebGPU's too: its deltas run as compute passes
    const deep = prepareRender({
      settings: { backend: 'webgpu' },
      keyframes: [
        {
          fractal: { type: 'mandelbrot', iterations: 500 },
          render: {
            method: 'complexPlot',
            precision: 'perturbation',
            center: ['-0.75', '0.1'],
            scale: '1e-50',
          },
        },
      ],
    });
    expect(deep).toMatchObject({ ok: true, backend: 'webgpu' });
    const bulb = {
      settings: { backend: 'webgpu' },
      keyframes: [{ fractal: { type: 'mandelbulb' }, shader: { type: 'surface' } }],
    };
    expect(prepareRender(bulb)).toMatchObject({ ok: true, backend: 'webgpu' });
    const drawing = prepareRender({
      settings: { backend: 'webgpu' },
      keyframes: [{ fractal: { type: 'koch' } }],
    });
    expect(drawing.ok && drawing.backend).toBe('canvas2d');
  });

  it('rejects invalid documents with the path of the field', () => {
    expect(error({ keyframes: [{ fractal: { type: 'mandelbrot', iterations: 0 } }] })).toBe(
      'keyframes[0].fractal.iterations: expected an integer ≥ 1',
    );
    expect(error('{"settings":')).toMatch(/^not valid JSON: /);
    expect(error(42)).toBe('expected a Chaos document (a JSON object)');
  });

  it('rejects bad overrides naming the field they land on', () => {
    expect(error(doc, { width: 0 })).toBe('settings.width: expected an integer ≥ 1');
    expect(error(doc, { height: 2.5 })).toBe('settings.height: expected an integer ≥ 1');
    expect(error(doc, { backend: 'metal' })).toBe(
      'settings.backend: expected one of "auto", "webgl2", "webgpu"',
    );
    expect(error(doc, { precision: 'f128' })).toMatch(
      /^keyframes\[0\]\.render\.precision: expected one of "auto", "f32"/,
    );
    expect(error(doc, { keyframe: 2 })).toBe('keyframe: no keyframe 2; the document has 2 (0 to 1)');
    expect(error(doc, { keyframe: -1 })).toBe('keyframe: expected an integer ≥ 0');
    expect(error(doc, { colour: 'red' } as never)).toMatch(/colour/);
    expect(error(doc, { sliceIterations: 0 })).toBe('sliceIterations: expected an integer ≥ 1');
    expect(error(doc, { sliceIterations: 1.5 })).toBe('sliceIterations: expected an integer ≥ 1');
  });

  it('passes iterations per draw on to the renderer', () => {
    const result = prepareRender(doc, { sliceIterations: 256 });
    expect(result.ok && result.sliceIterations).toBe(256);
    expect(prepareRender(doc).ok && 'sliceIterations' in prepareRender(doc)).toBe(false);
  });
});

describe('export sizes', () => {
  it('accepts any side the schema allows for pixel scenes, and refuses a line drawing past one canvas', () => {
    expect(prepareRender(doc, { width: 65536, height: 65536 }).ok).toBe(true);
    const tree = { keyframes: [{ fractal: { type: 'tree' } }] };
    expect(prepareRender(tree, { width: 16384, height: 100 }).ok).toBe(true);
    expect(error(tree, { width: 40000, height: 100 })).toBe(
      'settings.width: a line drawing is drawn on one canvas, at most 16384 pixels a side; got 40000×100',
    );
    expect(error(tree, { width: 100, height: 20000 })).toMatch(/^settings\.height: /);
  });
});
