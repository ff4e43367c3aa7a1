import { describe, expect, it } from 'vitest';
import { parseDocument } from '../../src/document/document.ts';
import { float32MarginLog10 } from '../../src/precision/choose.ts';
import type { DeviceProfile } from '../../src/precision/choose.ts';
import { awaitsDevice, keyframeScene } from '../../src/scene/sceneSpec.ts';

function scene(render: Record<string, unknown>, size = { width: 640, height: 360 }, device?: DeviceProfile) {
  const parsed = parseDocument({ keyframes: [{ render }] });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return keyframeScene(parsed.doc.keyframes[0]!, size, device);
}

const SOFTWARE: DeviceProfile = { softwareGl: true, renderer: 'SwiftShader' };
const HARDWARE: DeviceProfile = { softwareGl: false, renderer: 'a GPU' };
const SEAHORSE_1E5 = { center: ['-0.7436438870371587', '0.1318259042053120'], scale: '1e-5' };

describe('scene spec', () => {
  it('is a pure function of the keyframe and the size', () => {
    const a = scene({ center: ['-0.5', '0'], scale: '2.5' });
    const b = scene({ center: ['-0.5', '0'], scale: '2.5' });
    expect(a.program).toEqual(b.program);
    expect(a.width).toBe(640);
    expect(a.notices).toEqual([]);
  });

  it('is a pure function of the keyframe, the size and the device: no state carries between calls', () => {
    const first = scene(SEAHORSE_1E5, undefined, SOFTWARE);
    // a spec for another device in between changes nothing of the next one for the first device
    const other = scene(SEAHORSE_1E5, undefined, HARDWARE);
    const again = scene(SEAHORSE_1E5, undefined, SOFTWARE);
    expect(again).toEqual(first);
    expect(first.precision).toBe('perturbation-f64');
    expect(other.precision).toBe('df64');
    // without a device the spec says it waits for one, whatever was asked before
    expect(awaitsDevice(scene(SEAHORSE_1E5))).toBe(true);
    expect(awaitsDevice(first)).toBe(false);
  });

  it('measures how many float32 steps a pixel spans', () => {
    expect(10 ** float32MarginLog10(['-0.5', '0'], '2.5', 360)).toBeGreaterThan(1e4);
    expect(10 ** float32MarginLog10(['-0.7436', '0.1318'], '1e-5', 360)).toBeLessThan(2);
  });

  it('says plainly when a forced float32 view is deeper than float32 resolves', () => {
    const deep = scene({
      center: ['-0.7436438870371587', '0.1318259042053120'],
      scale: '1e-5',
      precision: 'f32',
    });
    expect(deep.precision).toBe('f32');
    expect(deep.notices.join(' ')).toMatch(/float32/);
  });

  it('passes the view to the program as the pixel contract needs it', () => {
    const spec = scene({ center: ['0.25', '-0.5'], scale: '3', rotation: 0.5 });
    const method = spec.program!.color.find((part) => part.chunks.includes('method/complexPlot'))!;
    expect(method.uniforms.r_center).toEqual([0.25, -0.5]);
    expect(method.uniforms.r_pixelSize).toBeCloseTo(3 / 360, 15);
    expect(method.uniforms.r_rotation).toEqual([Math.cos(0.5), Math.sin(0.5)]);
  });
});
