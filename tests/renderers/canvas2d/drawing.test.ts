import { describe, expect, it } from 'vitest';
import { keyframeSchema } from '../../../src/document/schema.ts';
import { clipPolygon, clipSegment } from '../../../src/renderers/canvas2d/drawing.ts';
import { pngTiles } from '../../../src/renderers/canvas2d/index.ts';
import { sceneDrawing } from '../../../src/renderers/canvas2d/sceneDrawing.ts';
import { drawingToSvg } from '../../../src/renderers/canvas2d/svg.ts';
import { keyframeScene } from '../../../src/scene/sceneSpec.ts';

const scene = (
  fractal: Record<string, unknown>,
  render: Record<string, unknown> = {},
  width = 320,
  height = 180,
) =>
  keyframeScene(keyframeSchema.parse({ fractal, render: { method: 'draw', ...render } }), { width, height });

describe('clipping', () => {
  it('clips segments to the rectangle (Liang–Barsky)', () => {
    expect(clipSegment(-10, 5, 20, 5, 0, 0, 10, 10)).toEqual([0, 5, 10, 5]);
    expect(clipSegment(2, 2, 3, 3, 0, 0, 10, 10)).toEqual([2, 2, 3, 3]);
    expect(clipSegment(-5, -5, -1, 20, 0, 0, 10, 10)).toBeNull();
    const [x0, y0, x1, y1] = clipSegment(-1e9, -1e9, 1e9, 1e9, 0, 0, 10, 10)!;
    expect([x0, y0, x1, y1].map((v) => Math.round(v * 1e6) / 1e6)).toEqual([0, 0, 10, 10]);
  });

  it('clips polygons to the rectangle (Sutherland–Hodgman)', () => {
    const clipped = clipPolygon([-5, -5, 5, -5, 5, 5, -5, 5], 0, 0, 10, 10);
    const corners = [];
    for (let i = 0; i < clipped.length; i += 2) corners.push(`${clipped[i]! + 0},${clipped[i + 1]! + 0}`);
    expect(corners.sort()).toEqual(['0,0', '0,5', '5,0', '5,5']);
    expect(clipPolygon([20, 20, 30, 20, 30, 30], 0, 0, 10, 10)).toEqual([]);
  });
});

describe('scene drawings', () => {
  it('batches primitives by color: a solid Koch snowflake is one stroke path', () => {
    const drawing = sceneDrawing(scene({ type: 'koch' }));
    expect(drawing.width).toBe(320);
    expect(drawing.height).toBe(180);
    const solid = sceneDrawing(
      keyframeScene(
        keyframeSchema.parse({ fractal: { type: 'koch' }, shader: { type: 'solid', color: '#ff8800' } }),
        { width: 320, height: 180 },
      ),
    );
    expect(solid.strokes).toHaveLength(1);
    expect(solid.strokes[0]!.rgb).toBe(0xff8800);
    expect(solid.strokes[0]!.segments.length / 4).toBe(solid.counts.segments);
    expect(drawing.strokes.length).toBeGreaterThan(10);
  });

  it('keeps everything inside the image plus its margin, whatever the zoom', () => {
    const deep = sceneDrawing(scene({ type: 'tree' }, { center: ['0.0123', '-0.6'], scale: '1e-9' }));
    for (const batch of deep.strokes) for (const v of batch.segments) expect(Math.abs(v)).toBeLessThan(400);
    const carpet = sceneDrawing(
      scene({ type: 'sierpinskiCarpet' }, { center: ['0.4', '0.4'], scale: '0.01' }),
    );
    for (const batch of carpet.fills) for (const v of batch.points) expect(Math.abs(v)).toBeLessThan(400);
  });

  it('draws huge circles as the visible part of their arc, within 0.05 px', () => {
    // deep near the enclosing circle of the gasket: its radius is millions of pixels
    const drawing = sceneDrawing(scene({ type: 'apollonian' }, { center: ['0', '-1.15'], scale: '1e-6' }));
    const segments = drawing.strokes.flatMap((b) => [...b.segments]);
    expect(drawing.circles.flatMap((b) => [...b.values]).every((v) => Math.abs(v) < 1e5)).toBe(true);
    // The enclosing circle passes through the view center: the arc crosses the middle of the image there.
    let crossings = 0;
    for (let i = 0; i < segments.length; i += 4) {
      const [x0, y0, x1, y1] = segments.slice(i, i + 4) as [number, number, number, number];
      if ((x0 - 160) * (x1 - 160) > 0) continue;
      crossings++;
      expect(Math.abs(y0 + ((y1 - y0) * (160 - x0)) / (x1 - x0) - 90)).toBeLessThan(0.05);
    }
    // the enclosing circle and the gap circle that touches it at the bottom
    expect(crossings).toBe(2);
  });

  it('splits a PNG into tiles that cover the image once, and each tile draws its own part', () => {
    const tiles = pngTiles(9000, 5000);
    expect(tiles).toHaveLength(3 * 2);
    expect(tiles.reduce((a, t) => a + t.width * t.height, 0)).toBe(9000 * 5000);
    const spec = scene({ type: 'koch' }, {}, 640, 360);
    const whole = sceneDrawing(spec).counts.segments;
    const parts = pngTiles(640, 360, 200).map((tile) => sceneDrawing(spec, { tile }).counts.segments);
    expect(parts.reduce((a, b) => a + b, 0)).toBeGreaterThanOrEqual(whole);
    expect(Math.max(...parts)).toBeLessThan(whole);
  });

  it('writes an SVG of the document size with the same primitives', () => {
    const spec = scene({ type: 'sierpinskiTriangle', depth: 3 }, {}, 400, 300);
    const svg = drawingToSvg(sceneDrawing(spec));
    expect(svg).toMatch(
      /^<svg xmlns="http:\/\/www\.w3\.org\/2000\/svg" width="400" height="300" viewBox="0 0 400 300">/,
    );
    expect(svg.match(/Z/g)).toHaveLength(27);
    expect(svg.endsWith('</svg>')).toBe(true);
    const circles = drawingToSvg(sceneDrawing(scene({ type: 'apollonian', depth: 1 })));
    expect(circles.match(/<circle /g)).toHaveLength(8);
  });
});
