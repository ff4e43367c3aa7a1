import type { Drawing } from './drawing.ts';
import { cssColor } from './paint.ts';

/** Two decimals are a hundredth of a pixel: finer than any viewer resolves, and short. */
const n = (v: number) => String(Math.round(v * 100) / 100);

/**
 * A Drawing as an SVG document of its own size: the same batches as the canvas (so the same culling),
 * one <path> per batch, circles as <circle>.
 */
export function drawingToSvg(drawing: Drawing): string {
  const { width, height } = drawing;
  const out: string[] = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" viewBox="0 0 ${width} ${height}">`,
    `<rect width="${width}" height="${height}" fill="${cssColor(drawing.background)}"/>`,
  ];
  for (const batch of drawing.fills) {
    const d: string[] = [];
    let k = 0;
    for (const count of batch.counts) {
      d.push(`M${n(batch.points[k]!)} ${n(batch.points[k + 1]!)}`);
      for (let i = 1; i < count; i++)
        d.push(`L${n(batch.points[k + 2 * i]!)} ${n(batch.points[k + 2 * i + 1]!)}`);
      d.push('Z');
      k += 2 * count;
    }
    out.push(`<path fill="${cssColor(batch.rgb)}" d="${d.join('')}"/>`);
  }
  for (const batch of drawing.strokes) {
    const s = batch.segments;
    const d: string[] = [];
    let lastX = NaN;
    let lastY = NaN;
    for (let i = 0; i < s.length; i += 4) {
      if (s[i] !== lastX || s[i + 1] !== lastY) d.push(`M${n(s[i]!)} ${n(s[i + 1]!)}`);
      d.push(`L${n(s[i + 2]!)} ${n(s[i + 3]!)}`);
      lastX = s[i + 2]!;
      lastY = s[i + 3]!;
    }
    out.push(
      `<path fill="none" stroke="${cssColor(batch.rgb)}" stroke-width="${batch.width}" stroke-linecap="round" ` +
        `stroke-linejoin="round" d="${d.join('')}"/>`,
    );
  }
  for (const batch of drawing.circles) {
    out.push(`<g fill="none" stroke="${cssColor(batch.rgb)}" stroke-width="${drawing.lineWidth}">`);
    const v = batch.values;
    for (let i = 0; i < v.length; i += 3)
      out.push(`<circle cx="${n(v[i]!)}" cy="${n(v[i + 1]!)}" r="${n(v[i + 2]!)}"/>`);
    out.push('</g>');
  }
  for (const batch of drawing.dots) {
    const v = batch.values;
    const d: string[] = [];
    for (let i = 0; i < v.length; i += 2) d.push(`M${n(v[i]! - 0.5)} ${n(v[i + 1]! - 0.5)}h1v1h-1Z`);
    out.push(`<path fill="${cssColor(batch.rgb)}" d="${d.join('')}"/>`);
  }
  out.push('</svg>');
  return out.join('\n');
}
