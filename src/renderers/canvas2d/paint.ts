import type { Drawing } from './drawing.ts';

export type Context2D = CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D;

export function cssColor(rgb: number): string {
  return '#' + rgb.toString(16).padStart(6, '0');
}

/**
 * Paints a Drawing: background, fills, strokes, circles, dots, one path per batch (a few state changes
 * however many primitives). Consecutive segments that share an end point continue one subpath.
 */
export function paintDrawing(ctx: Context2D, drawing: Drawing): void {
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.globalAlpha = 1;
  ctx.globalCompositeOperation = 'source-over';
  ctx.fillStyle = cssColor(drawing.background);
  ctx.fillRect(0, 0, drawing.width, drawing.height);
  for (const batch of drawing.fills) {
    ctx.beginPath();
    let k = 0;
    for (const count of batch.counts) {
      ctx.moveTo(batch.points[k]!, batch.points[k + 1]!);
      for (let i = 1; i < count; i++) ctx.lineTo(batch.points[k + 2 * i]!, batch.points[k + 2 * i + 1]!);
      ctx.closePath();
      k += 2 * count;
    }
    ctx.fillStyle = cssColor(batch.rgb);
    ctx.fill();
  }
  ctx.lineCap = 'round';
  ctx.lineJoin = 'round';
  for (const batch of drawing.strokes) {
    const s = batch.segments;
    ctx.beginPath();
    let lastX = NaN;
    let lastY = NaN;
    for (let i = 0; i < s.length; i += 4) {
      if (s[i] !== lastX || s[i + 1] !== lastY) ctx.moveTo(s[i]!, s[i + 1]!);
      ctx.lineTo(s[i + 2]!, s[i + 3]!);
      lastX = s[i + 2]!;
      lastY = s[i + 3]!;
    }
    ctx.strokeStyle = cssColor(batch.rgb);
    ctx.lineWidth = batch.width;
    ctx.stroke();
  }
  ctx.lineWidth = drawing.lineWidth;
  for (const batch of drawing.circles) {
    const v = batch.values;
    ctx.beginPath();
    for (let i = 0; i < v.length; i += 3) {
      ctx.moveTo(v[i]! + v[i + 2]!, v[i + 1]!);
      ctx.arc(v[i]!, v[i + 1]!, v[i + 2]!, 0, 2 * Math.PI);
    }
    ctx.strokeStyle = cssColor(batch.rgb);
    ctx.stroke();
  }
  for (const batch of drawing.dots) {
    const v = batch.values;
    ctx.beginPath();
    for (let i = 0; i < v.length; i += 2) ctx.rect(v[i]! - 0.5, v[i + 1]! - 0.5, 1, 1);
    ctx.fillStyle = cssColor(batch.rgb);
    ctx.fill();
  }
  ctx.restore();
}
