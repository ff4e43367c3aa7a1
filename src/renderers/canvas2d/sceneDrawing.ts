import { createLineView, type LineViewOptions } from '../../fractals/line/view.ts';
import { drawSchema } from '../../renderMethods/draw.ts';
import type { SceneSpec } from '../../scene/sceneSpec.ts';
import { DrawingBuilder, type Drawing } from './drawing.ts';

/**
 * A `draw` scene's primitives for the whole image or one tile: the fractal emits in view units, culled to
 * the view, and the builder batches them. Pure (no canvas), so it runs in workers and tests alike.
 */
export function sceneDrawing(spec: SceneSpec, opts: LineViewOptions = {}): Drawing {
  const { fractal, coloring } = spec;
  if (fractal.kind !== 'line')
    throw new Error(`render method draw needs a line fractal; ${fractal.id} is ${fractal.kind}`);
  if (!coloring.lineStyle) throw new Error(`coloring ${coloring.id} does not color line fractals`);
  const render = drawSchema.parse(spec.keyframe.render);
  const style = coloring.lineStyle(coloring.schema.parse(spec.keyframe.shader));
  const view = createLineView(render, spec.width, spec.height, { margin: 2 + render.lineWidth, ...opts });
  const builder = new DrawingBuilder(view, style, render.lineWidth);
  fractal.draw(fractal.schema.parse(spec.keyframe.fractal), view, builder);
  return builder.build();
}
