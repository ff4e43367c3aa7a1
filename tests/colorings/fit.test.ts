import { describe, expect, it } from 'vitest';
import { FIT_BINS, FIT_TOP_SHARE, fitLevel, fitted, levelQuantiles } from '../../src/colorings/fit.ts';
import { parseDocument } from '../../src/document/document.ts';
import type { Keyframe } from '../../src/document/schema.ts';
import { colorings, fractals } from '../../src/registry/registry.ts';
import type { EscapeFractalPlugin } from '../../src/plugins/types.ts';
import { complexPlotSchema } from '../../src/renderMethods/complexPlot.ts';
import { pixelToPoint } from '../../src/core/pixelContract.ts';
import { coloringContext, keyframeScene } from '../../src/scene/sceneSpec.ts';
import { SEAHORSE } from '../support/referenceCases.ts';

const WIDTH = 64;
const HEIGHT = 36;

function seahorseKeyframe(fit: 'view' | 'cycle'): Keyframe {
  const parsed = parseDocument({
    keyframes: [
      {
        fractal: { type: 'mandelbrot', iterations: 5000 },
        render: { method: 'complexPlot', center: [...SEAHORSE], scale: '1e-12' },
        shader: { type: 'smooth', fit },
      },
    ],
  });
  if (!parsed.ok) throw new Error(parsed.errors.join('; '));
  return parsed.doc.keyframes[0]!;
}

/** The CPU reference image of a keyframe (fractal reference, then the coloring with the scene's levels). */
function referenceImage(keyframe: Keyframe): [number, number, number][] {
  const spec = keyframeScene(keyframe, { width: WIDTH, height: HEIGHT });
  const fractal = spec.fractal as EscapeFractalPlugin;
  const at = fractal.reference(fractal.schema.parse(keyframe.fractal), { needs: [] });
  const coloring = colorings.require(keyframe.shader.type);
  const color = coloring.reference!(coloring.schema.parse(keyframe.shader), coloringContext(spec));
  const render = complexPlotSchema.parse(keyframe.render);
  const center: [number, number] = [Number(render.center[0]), Number(render.center[1])];
  const out: [number, number, number][] = [];
  for (let j = 0; j < HEIGHT; j++)
    for (let i = 0; i < WIDTH; i++) {
      const [x, y] = pixelToPoint(i, j, WIDTH, HEIGHT, center, Number(render.scale));
      out.push(color(at(x, y), i, j));
    }
  return out;
}

/** Spread of a picture's brightness: relative luminance of the 95th minus the 5th percentile pixel. */
function luminanceSpread(pixels: readonly (readonly [number, number, number])[]): number {
  const lum = pixels.map(([r, g, b]) => 0.2126 * r + 0.7152 * g + 0.0722 * b).sort((a, b) => a - b);
  return lum[Math.floor(lum.length * 0.95)]! - lum[Math.floor(lum.length * 0.05)]!;
}

describe('palette fitted to the view', () => {
  it('maps levels to the share of samples below them', () => {
    const levels = levelQuantiles(Array.from({ length: 1001 }, (_, k) => k / 1000))!;
    expect(levels).toHaveLength(FIT_BINS + 1);
    expect(levels[0]).toBe(0);
    // the top share of the view lies above the fitted range, at the end of the palette
    const top = 1 - FIT_TOP_SHARE;
    expect(levels[FIT_BINS]).toBeCloseTo(top, 12);
    for (const v of [0.1, 0.37, 0.5, 0.93]) expect(fitted(levels, v)).toBeCloseTo(v / top, 12);
    expect(fitted(levels, 0.99)).toBe(1);
    expect(fitted(levels, -1)).toBe(0);
    expect(fitted(levels, 2)).toBe(1);
    expect(fitted(levels, NaN)).toBe(0);
    expect(levelQuantiles([])).toBeUndefined();
    expect(fitLevel(-1)).toBe(0);
    expect(fitLevel(Infinity)).toBeCloseTo(Math.log(1e30), 9);
  });

  it('keeps its levels when points at the limit escape past every other, up to the top share', () => {
    const escaped = Array.from({ length: 440 }, (_, k) => Math.log(2000 + 5 * k + ((k * 37) % 11)));
    // 6 of 446 points still running at the limit, then escaping at counts above all the others
    const running = levelQuantiles([...escaped], 6)!;
    const later = levelQuantiles([...escaped, ...[4300, 4500, 5000, 6000, 7000, 8000].map(Math.log)])!;
    expect(later).toEqual(running);
    expect(running[FIT_BINS]).toBeLessThan(Math.log(4300));
    // with none escaped there is nothing to fit, however many are running
    expect(levelQuantiles([], 10)).toBeUndefined();
  });

  it('spreads the seahorse view at 1e-12 and 5000 iterations over the palette', () => {
    const fitSpread = luminanceSpread(referenceImage(seahorseKeyframe('view')));
    const cycleSpread = luminanceSpread(referenceImage(seahorseKeyframe('cycle')));
    console.info(`luminance p95 − p5: fitted ${fitSpread.toFixed(3)}, cycled ${cycleSpread.toFixed(3)}`);
    expect(fitSpread).toBeGreaterThanOrEqual(0.5);
    expect(cycleSpread).toBeLessThan(0.5); // the mapping of version 1: almost uniform dark blue
  });

  it('gives the same levels at every output size (app, thumbnail, CLI agree)', () => {
    const keyframe = seahorseKeyframe('view');
    const a = keyframeScene(keyframe, { width: 1280, height: 720 }).viewLevels;
    const b = keyframeScene(keyframe, { width: 96, height: 54 }).viewLevels;
    expect(a).toBeDefined();
    expect(b).toEqual(a);
    const uniforms = keyframeScene(keyframe, { width: 64, height: 36 }).program!.color.flatMap((p) =>
      Object.entries(p.uniforms),
    );
    expect(Object.fromEntries(uniforms)).toMatchObject({ c_fit: 1, c_fitLevels: a });
  });

  it('is the default for new keyframes and falls back to cycling where nothing escapes', () => {
    const fresh = parseDocument({});
    expect(fresh.ok && fresh.doc.keyframes[0]!.shader).toMatchObject({ type: 'smooth', fit: 'view' });
    const inside = parseDocument({
      keyframes: [{ render: { method: 'complexPlot', center: ['-0.1', '0'], scale: '0.01' } }],
    });
    if (!inside.ok) throw new Error(inside.errors.join('; '));
    const spec = keyframeScene(inside.doc.keyframes[0]!, { width: 32, height: 18 });
    expect(spec.viewLevels).toBeUndefined();
    const uniforms = Object.fromEntries(spec.program!.color.flatMap((p) => Object.entries(p.uniforms)));
    expect(uniforms.c_fit).toBe(0);
    expect(fractals.require('mandelbrot').defaultColoring).toBe('smooth');
  });
});
