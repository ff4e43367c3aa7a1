import { supportOf as support } from '../../support/deepSupport.ts';
import { describe, expect, it } from 'vitest';
import { parseDocument, serializeDocument, parseDocumentJson } from '../../../src/document/document.ts';
import { assemble } from '../../../src/shaders/assemble.ts';
import { chunkLibraries } from '../../../src/shaders/library.ts';
import { keyframeScene, type SceneSpec } from '../../../src/scene/sceneSpec.ts';
import { decimalLog10 } from '../../../src/core/decimal.ts';
import { choosePrecision, type DeviceProfile } from '../../../src/precision/choose.ts';
import { glDeviceProfile } from '../../../src/renderers/webgl2/device.ts';
import { SEAHORSE } from '../../support/referenceCases.ts';
import { nagaAvailable, sceneNagaErrors } from '../../shaders/nagaGlsl.ts';

function scene(
  keyframe: Record<string, unknown>,
  width = 640,
  height = 360,
  device: DeviceProfile = HARDWARE,
): SceneSpec {
  const parsed = parseDocument({ keyframes: [keyframe] });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return keyframeScene(parsed.doc.keyframes[0]!, { width, height }, device);
}

const HARDWARE: DeviceProfile = { softwareGl: false, renderer: 'ANGLE (NVIDIA, H100)' };
const SWIFTSHADER: DeviceProfile = {
  softwareGl: true,
  renderer: 'ANGLE (Google, Vulkan 1.3.0 (SwiftShader Device (Subzero)), SwiftShader driver)',
};

describe('auto precision', () => {
  it('keeps float32 for shallow views and loads no deep chunk', () => {
    const spec = scene({
      fractal: { type: 'mandelbrot' },
      render: { method: 'complexPlot', center: ['-0.5', '0'], scale: '2.5' },
    });
    expect(spec.precision).toBe('f32');
    expect(spec.deep).toBeUndefined();
    const chunks = assemble(chunkLibraries.glsl, { language: 'glsl', parts: spec.program!.color }).chunks;
    expect(chunks.some((c) => c.startsWith('deep/'))).toBe(false);
  });
  it('switches to perturbation at depth, with no float32 fractal chunk in the program', () => {
    const spec = scene({
      fractal: { type: 'mandelbrot', iterations: 5000 },
      render: { method: 'complexPlot', center: SEAHORSE, scale: '1e-12' },
    });
    expect(spec.precision).toBe('perturbation');
    expect(spec.deep?.center).toEqual(SEAHORSE);
    for (const output of ['raw', 'color'] as const) {
      const chunks = assemble(chunkLibraries.glsl, { language: 'glsl', parts: spec.program![output] }).chunks;
      expect(chunks).not.toContain('fractal/mandelbrot');
      expect(chunks).not.toContain('method/complexPlot');
    }
    expect(spec.notices).toEqual([]);
  });
  it('on a software GL runs deep deltas as doubles on the CPU: the program holds only the coloring', () => {
    const keyframe = {
      fractal: { type: 'mandelbrot', iterations: 5000 },
      render: { method: 'complexPlot', center: SEAHORSE, scale: '1e-12' },
    };
    const spec = scene(keyframe, 640, 360, SWIFTSHADER);
    expect(spec.precision).toBe('perturbation-f64');
    expect(spec.deep?.deltas).toBe('double');
    expect(spec.program!.raw).toEqual([]);
    const chunks = assemble(chunkLibraries.glsl, { language: 'glsl', parts: spec.program!.color }).chunks;
    expect(chunks.filter((c) => c.startsWith('deep/'))).toEqual(['deep/colorize']);
    // forcing the GPU's float32 deltas still works there, and a hardware GPU keeps them under auto
    const forced = scene(
      { ...keyframe, render: { ...keyframe.render, precision: 'perturbation' } },
      640,
      360,
      SWIFTSHADER,
    );
    expect(forced.deep?.deltas).toBe('plain');
    expect(scene(keyframe, 640, 360, HARDWARE).precision).toBe('perturbation');
    // df64's range too: the CPU's doubles are faster there on a software GL
    const df64View = { ...keyframe, render: { ...keyframe.render, scale: '1e-5' } };
    expect(scene(df64View, 640, 360, SWIFTSHADER).precision).toBe('perturbation-f64');
    expect(scene(df64View, 640, 360, HARDWARE).precision).toBe('df64');
    // shallow views stay float32 on any device
    expect(scene({ render: { method: 'complexPlot' } }, 640, 360, SWIFTSHADER).precision).toBe('f32');
  });
  it('forced double deltas work on any GPU down to 1e-289 and fall back with a notice below', () => {
    const cap = support({ type: 'mandelbrot' });
    const at = (scale: string) => choosePrecision('perturbation-f64', cap, SEAHORSE, scale, 360);
    expect(at('1e-280').precision).toBe('perturbation-f64');
    expect(at('1e-280').notices).toEqual([]);
    const deep = at('1e-300');
    expect(deep.precision).toBe('perturbation');
    expect(deep.notices.join(' ')).toMatch(/double deltas reach pixels of about 1e-289/);
    const auto = choosePrecision('auto', cap, SEAHORSE, '1e-300', 360, {
      device: SWIFTSHADER,
    });
    expect(auto.precision).toBe('perturbation');
  });
  it('tells a software rasterizer from a GPU by the renderer string', () => {
    const fake = (name: string) =>
      ({
        RENDERER: 0x1f01,
        getExtension: () => ({ UNMASKED_RENDERER_WEBGL: 0x9246 }),
        getParameter: (p: number) => (p === 0x9246 ? name : 'WebKit WebGL'),
      }) as unknown as WebGL2RenderingContext;
    expect(glDeviceProfile(fake(SWIFTSHADER.renderer)).softwareGl).toBe(true);
    expect(glDeviceProfile(fake('llvmpipe (LLVM 15.0.6, 256 bits)')).softwareGl).toBe(true);
    expect(
      glDeviceProfile(fake('ANGLE (Apple, ANGLE Metal Renderer: Apple M2, Unspecified Version)')).softwareGl,
    ).toBe(false);
    expect(
      glDeviceProfile(fake('ANGLE (NVIDIA, NVIDIA GeForce RTX 4090 Direct3D11 vs_5_0 ps_5_0)')).renderer,
    ).toMatch(/4090/);
  });
  it('reports float32 as inadequate for pub-cusp-1e-14 and never picks it', () => {
    const cap = support({ type: 'mandelbrot' });
    expect(choosePrecision('auto', cap, ['0.25000001', '0'], '1e-14', 360).precision).toBe('perturbation');
    const forced = choosePrecision('f32', cap, ['0.25000001', '0'], '1e-14', 360);
    expect(forced.precision).toBe('f32');
    expect(forced.notices.join(' ')).toMatch(/float32 is inadequate/);
    const spec = scene({
      fractal: { type: 'mandelbrot', iterations: 100000 },
      render: { method: 'complexPlot', center: ['0.25000001', '0'], scale: '1e-14', precision: 'f32' },
    });
    expect(spec.notices.join(' ')).toMatch(/float32 is inadequate/);
  });
  it('falls back with a notice where perturbation cannot go (non-integer Julia power)', () => {
    const spec = scene({
      fractal: { type: 'julia', power: 2.5 },
      render: { method: 'complexPlot', center: ['0', '0'], scale: '1e-20' },
    });
    expect(spec.precision).toBe('f32');
    expect(spec.notices.join(' ')).toMatch(/integer power/);
  });
  it('reads log10 of decimals far below double range', () => {
    expect(decimalLog10('1e-1000')).toBeCloseTo(-1000, 10);
    expect(decimalLog10('0.00025')).toBeCloseTo(Math.log10(0.00025), 10);
    expect(decimalLog10('2.5')).toBeCloseTo(Math.log10(2.5), 10);
  });
});

describe('decimal round trip at depth', () => {
  it('a 1e-300 view survives the document file unchanged, digit for digit', () => {
    const center = [
      '-1.7499999999999999999999999999999999999999999999999999999999999999999999999999123456789',
      '0.0000000000000000000000000000000000000000000000000000000000000000000000000000000000001',
    ];
    const parsed = parseDocument({
      keyframes: [
        { fractal: { type: 'mandelbrot' }, render: { method: 'complexPlot', center, scale: '3.14e-300' } },
      ],
    });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    const again = parseDocumentJson(serializeDocument(parsed.doc));
    if (!again.ok) throw new Error(again.errors.join('; '));
    const render = again.doc.keyframes[0]!.render as unknown as { center: string[]; scale: string };
    expect(render.center).toEqual(center);
    expect(render.scale).toBe('3.14e-300');
    const spec = keyframeScene(again.doc.keyframes[0]!, { width: 64, height: 36 });
    expect(spec.deep?.center).toEqual(center);
    expect(spec.deep?.scale).toBe('3.14e-300');
  });
});

describe.skipIf(!nagaAvailable)('deep programs validate (naga)', () => {
  // extended-exponent deltas at 1e-300; plain float32 deltas where the pixels are inside float32's range
  const variants: Record<string, Record<string, unknown> & { scale?: string }> = {
    'mandelbrot p2': { fractal: { type: 'mandelbrot' } },
    'mandelbrot p3': { fractal: { type: 'mandelbrot', power: 3 } },
    'julia p2': { fractal: { type: 'julia' } },
    'julia p4 trap': { fractal: { type: 'julia', power: 4 }, shader: { type: 'orbitTrap' } },
    'mandelbrot p2 plain deltas': { fractal: { type: 'mandelbrot' }, scale: '1e-20' },
    'julia p3 plain deltas': { fractal: { type: 'julia', power: 3 }, scale: '1e-20' },
  };
  for (const [name, { scale, ...kf }] of Object.entries(variants)) {
    it(name, () => {
      const spec = scene(
        {
          ...kf,
          render: {
            method: 'complexPlot',
            center: ['0', '1'],
            scale: scale ?? '1e-300',
            precision: 'perturbation',
          },
        },
        64,
        36,
      );
      expect(spec.precision).toBe('perturbation');
      expect(spec.deep?.deltas).toBe(scale ? 'plain' : 'extended');
      expect(sceneNagaErrors(spec, name)).toEqual([]);
    });
  }
});
