import { describe, expect, it } from 'vitest';
import { RenderAborted } from '../../src/core/work.ts';
import { df64Refusal } from '../../src/renderers/df64Check.ts';
import { describeRenderFailure } from '../../src/renderers/failure.ts';
import { ContextLostError } from '../../src/renderers/renderer.ts';
import { ShaderAssemblyError } from '../../src/shaders/assemble.ts';

/** Internal text that must never reach a user: a driver log, a stack frame, an API's own words. */
function expectNoInternals(message: string, raw: Error): void {
  expect(message).not.toContain(raw.message);
  expect(message).not.toMatch(/\bat \w+ \(|\.ts:\d+|ERROR: 0:|undefined|\[object/);
  // a sentence: what failed, then what to do
  expect(message).toMatch(/^The [\w-]+ (render )?(failed|stopped)[^.]*\..+\.$/);
}

describe('render failure messages', () => {
  const cases: [string, Error, RegExp][] = [
    ['a lost context', new ContextLostError(), /GPU context was lost during the render.*render again/],
    [
      'a shader the driver refuses',
      new Error("shader failed to compile: ERROR: 0:812: 'r_steps' : undeclared identifier"),
      /could not compile the scene's shader\. Lower the iterations/,
    ],
    [
      'a forced WebGPU backend with no adapter',
      Object.assign(new Error('backend webgpu: the browser offers no WebGPU adapter'), {
        name: 'WebGPUUnavailableError',
      }),
      /no WebGPU adapter, and the document asks for the webgpu backend\. Choose the backend auto or webgl2/,
    ],
    [
      'a WGSL module the device rejects',
      Object.assign(new Error("WGSL method/complexPlot: 12:3 unresolved value 'undeclaredName'"), {
        name: 'WebGPUValidationError',
      }),
      /GPU rejected the scene's WebGPU program\. Choose the backend webgl2/,
    ],
    [
      'a program that cannot be assembled',
      new ShaderAssemblyError('slot "color" has no chunk for coloring x'),
      /cannot be drawn on the GPU\. Choose another render method or coloring/,
    ],
    [
      'a failed allocation',
      new RangeError('Array buffer allocation failed'),
      /not enough memory for a picture of 32000×32000\. Choose a smaller size/,
    ],
    [
      'a stopped worker',
      new Error('perturbation worker failed: Uncaught RangeError: Maximum call stack size exceeded'),
      /deep-zoom render failed: one of its background workers stopped.*Render again/,
    ],
    [
      "a renderer's unexpected exception",
      new TypeError("Cannot read properties of undefined (reading 'texture')"),
      /reason the app does not recognise\. Nothing was changed or written; render again/,
    ],
  ];
  for (const [name, error, expected] of cases) {
    it(`words ${name} as what failed and what to do`, () => {
      const message = describeRenderFailure(error, { width: 32000, height: 32000 });
      expect(message).toMatch(expected);
      expectNoInternals(message, error);
    });
  }

  it('words an adapter that failed the df64 self-test in the refusal’s own words: the operation, the way out', () => {
    const refusal = df64Refusal({
      passed: false,
      failed: 'twoSum',
      detail: 'case 1: got (1, 0), exact (1, 1e-9)',
    });
    const error = Object.assign(new Error(refusal), { name: 'WebGPUDf64Error' });
    expect(describeRenderFailure(error)).toBe(
      'The render failed: the document asks for the webgpu backend, and webgpu failed its df64 self-test on ' +
        'this adapter: twoSum was not exact (case 1: got (1, 0), exact (1, 1e-9)), so its compiler does not ' +
        'keep float-float arithmetic; use backend webgl2 or auto, or precision f32 or perturbation.',
    );
  });

  it('words a backend the document forces and the view refused in the refusal’s own words', () => {
    const error = Object.assign(
      new Error('settings.backend: webgpu failed its df64 self-test on this adapter'),
      {
        name: 'BackendChoiceError',
      },
    );
    expect(describeRenderFailure(error)).toBe(
      'The render failed: settings.backend: webgpu failed its df64 self-test on this adapter.',
    );
  });

  it('names the size only when it is known', () => {
    expect(describeRenderFailure(new RangeError('Invalid typed array length: 4096000000'))).toBe(
      'The render failed: there was not enough memory for a picture. Choose a smaller size, or close other ' +
        'tabs and render again.',
    );
  });

  it('words a thrown non-error too', () => {
    expect(describeRenderFailure('boom')).toMatch(
      /^The render failed for a reason the app does not recognise/,
    );
    expect(describeRenderFailure(new RenderAborted())).not.toContain('cancelled');
  });
});
