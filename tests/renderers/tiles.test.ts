import { describe, expect, it } from 'vitest';
import { planTiles } from '../../src/renderers/tiles.ts';

function coverage(width: number, height: number, tiles: ReturnType<typeof planTiles>): Uint8Array {
  const hits = new Uint8Array(width * height);
  for (const t of tiles)
    for (let y = t.y; y < t.y + t.height; y++)
      for (let x = t.x; x < t.x + t.width; x++) hits[y * width + x]!++;
  return hits;
}

describe('planTiles', () => {
  it('covers every pixel exactly once', () => {
    for (const [w, h, cost] of [
      [1, 1, 1],
      [640, 360, 1000],
      [1920, 1080, 100000],
      [8000, 8000, 20],
      [7, 3000, 1e6],
    ] as const) {
      const tiles = planTiles(w, h, cost, { maxSide: 4096 });
      expect(coverage(w, h, tiles).every((n) => n === 1)).toBe(true);
    }
  });

  it('keeps each draw within the budget and the texture limit', () => {
    const tiles = planTiles(8000, 8000, 1000, { maxSide: 4096, budget: 1e8 });
    for (const t of tiles) {
      expect(Math.max(t.width, t.height)).toBeLessThanOrEqual(4096);
      expect(t.width * t.height * 1000).toBeLessThanOrEqual(1e8);
    }
  });

  it('uses one draw when the image is cheap', () => {
    expect(planTiles(640, 360, 10)).toEqual([{ x: 0, y: 0, width: 640, height: 360 }]);
  });

  it('orders rows from the top of the image', () => {
    const tiles = planTiles(100, 100, 1, { maxSide: 50 });
    expect(tiles[0]).toEqual({ x: 0, y: 50, width: 50, height: 50 });
  });
});
