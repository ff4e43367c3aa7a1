import { describe, expect, it } from 'vitest';
import { COST_CELL, CostMap, costTiles, type CostTileOptions } from '../../src/renderers/costTiles.ts';
import type { TileRect } from '../../src/renderers/tiles.ts';

/**
 * A ray-marched frame's cost, ms per pixel: empty sky is cheap, a disc (the fractal) costs a hundred times
 * more, its rim (rays grazing the surface, marching to the step cap) a thousand times more.
 */
function sceneCost(width: number, height: number): (x: number, y: number) => number {
  const r = 0.3 * Math.min(width, height);
  return (x, y) => {
    const d = Math.hypot(x - width / 2, y - height / 2);
    return d > r + 3 ? 1e-3 : d > r - 3 ? 3e-1 : 3e-2;
  };
}

/** The true time of a tile under `cost`, and whether the tiles cover each pixel exactly once. */
function drawAll(
  map: CostMap,
  opts: CostTileOptions,
  cost: (x: number, y: number) => number,
  covered?: Uint8Array,
  fixedMs = 0,
): { tiles: TileRect[]; ms: number[] } {
  const tiles: TileRect[] = [];
  const ms: number[] = [];
  for (const tile of costTiles(map, opts)) {
    let t = 0;
    for (let y = tile.y; y < tile.y + tile.height; y++)
      for (let x = tile.x; x < tile.x + tile.width; x++) {
        t += cost(x, y);
        if (covered) covered[y * map.width + x]!++;
      }
    // measured as it lands, with what every draw pays on top: the next tile is cut knowing it
    map.record(tile, t + fixedMs);
    tiles.push(tile);
    ms.push(t);
  }
  return { tiles, ms };
}

const opts = (over: Partial<CostTileOptions> = {}): CostTileOptions => ({
  targetMs: 25,
  maxPixels: 1e9,
  unseen: 3e-2,
  ...over,
});

describe('tiles cut to a measured cost map', () => {
  for (const [width, height] of [
    [1280, 800],
    [333, 77],
    [16, 16],
    [1, 1],
  ] as const) {
    it(`cover a ${width}×${height} image exactly once, each sample`, () => {
      const map = new CostMap(width, height);
      const cost = sceneCost(width, height);
      for (let sample = 0; sample < 3; sample++) {
        const covered = new Uint8Array(width * height);
        drawAll(map, opts(), cost, covered);
        expect(covered.every((n) => n === 1)).toBe(true);
      }
    });
  }

  it('start at the top left and read down the image', () => {
    const [first] = costTiles(new CostMap(640, 400), opts());
    expect(first!.x).toBe(0);
    expect(first!.y + first!.height).toBe(400);
  });

  it('after one sample, keep every tile near the target: few in the sky, small on the surface', () => {
    const [width, height] = [1280, 800];
    const map = new CostMap(width, height);
    const cost = sceneCost(width, height);
    drawAll(map, opts(), cost);
    const { tiles, ms } = drawAll(map, opts(), cost);
    // over the target only where one cell alone costs more (the rim); a cell timed in a tile of mixed cost
    // carries the tile's mean, a little below its own
    for (let k = 0; k < tiles.length; k++) {
      const cell = tiles[k]!.width <= COST_CELL && tiles[k]!.height <= COST_CELL;
      if (!cell) expect(ms[k]).toBeLessThanOrEqual(25 * 1.2);
    }
    // tiles sized for the worst measured cost everywhere would need the whole frame's time at that density
    const uniform = (width * height * 3e-1) / 25;
    expect(tiles.length).toBeLessThan(uniform / 10);
    const whole = ms.reduce((a, b) => a + b, 0);
    // and not far more than the frame's work divided into target-sized pieces
    expect(tiles.length).toBeLessThan((4 * whole) / 25 + 50);
  });

  it('take an untimed rect at the densest cost seen, so sky tiles do not grow into the surface', () => {
    const [width, height] = [1280, 800];
    const map = new CostMap(width, height);
    // the caller's estimate is ten times too low: only the first dense tiles may overshoot, and not far
    const { tiles, ms } = drawAll(map, opts({ unseen: 3e-3 }), sceneCost(width, height));
    const long = tiles.filter(
      (tile, k) => ms[k]! > 25 * 1.0001 && (tile.width > COST_CELL || tile.height > COST_CELL),
    );
    expect(long.length).toBeLessThanOrEqual(4);
    expect(Math.max(...ms)).toBeLessThan(6 * 25);
  });

  it('never hold more pixels than allowed, whatever is predicted', () => {
    const map = new CostMap(1000, 1000);
    for (const tile of costTiles(map, opts({ unseen: 0, maxPixels: 4096 })))
      expect(tile.width * tile.height).toBeLessThanOrEqual(4096);
  });

  it('count the fixed part every tile pays apart: one larger than the target does not cut the image into cells', () => {
    const [width, height] = [1280, 800];
    const map = new CostMap(width, height);
    const cost = sceneCost(width, height);
    const fixedMs = 40;
    // a tile may grow by a bounded factor a sample while its cells' cost is unsure
    for (let sample = 0; sample < 3; sample++) drawAll(map, opts(), cost, undefined, fixedMs);
    const { tiles, ms } = drawAll(map, opts(), cost, undefined, fixedMs);
    expect(map.fixedMs).toBeGreaterThanOrEqual(fixedMs);
    expect(map.fixedMs).toBeLessThan(fixedMs + 25);
    // the pixels' own time keeps to the target, as without a fixed part
    for (let k = 0; k < tiles.length; k++) {
      const cell = tiles[k]!.width <= COST_CELL && tiles[k]!.height <= COST_CELL;
      if (!cell) expect(ms[k]).toBeLessThanOrEqual(25 * 1.2);
    }
    const whole = ms.reduce((a, b) => a + b, 0);
    expect(tiles.length).toBeLessThan((4 * whole) / 25 + 50);
    // every cell a tile of its own, as when the fixed part counted as the pixels': some 4000
    expect(tiles.length).toBeLessThan((width * height) / COST_CELL ** 2 / 4);
  });
});
