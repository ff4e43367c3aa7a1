import { describe, expect, it } from 'vitest';
import { TilePace, TILE_TARGET_MS } from '../../src/renderers/tilePace.ts';
import { DEFAULT_TILE_BUDGET } from '../../src/renderers/tiles.ts';

describe('tile pace', () => {
  it('starts at the watchdog budget and never exceeds it', () => {
    const pace = new TilePace(false);
    expect(pace.budget()).toBe(DEFAULT_TILE_BUDGET);
    pace.record(DEFAULT_TILE_BUDGET * 100, 5); // a very fast GPU
    expect(pace.budget()).toBe(DEFAULT_TILE_BUDGET);
  });

  it('shrinks tiles at once to the measured speed, so a tile takes about the target time', () => {
    const pace = new TilePace(false);
    // a tile of 1e8 pixel-iterations took 2 s: 5e4 per ms
    pace.record(1e8, 2000);
    expect(pace.budget()).toBeCloseTo(5e4 * TILE_TARGET_MS);
  });

  it('grows them back gently when tiles get quick, and ignores tiles too short to time', () => {
    const pace = new TilePace(false);
    pace.record(1e8, 2000);
    const slow = pace.budget();
    pace.record(1e8, 200); // ten times quicker
    const after = pace.budget();
    expect(after).toBeGreaterThan(slow);
    expect(after).toBeLessThan(10 * slow * 0.5);
    pace.record(1e9, 1);
    expect(pace.budget()).toBe(after);
  });

  it('takes a software rasterizer as slower until it has timed a tile, and each GPU keeps its own pace', () => {
    const software = new TilePace(true);
    const hardware = new TilePace(false);
    expect(software.budget()).toBeLessThan(hardware.budget());
    software.record(1e8, 2000);
    expect(hardware.budget()).toBe(DEFAULT_TILE_BUDGET);
  });

  it('sizes tiles for a longer target where a draw asks for one (deep-zoom passes), still under the budget', () => {
    const plain = new TilePace(true);
    const deep = new TilePace(true, 4 * TILE_TARGET_MS);
    expect(deep.budget()).toBeCloseTo(4 * plain.budget());
    plain.record(1e8, 2000);
    deep.record(1e8, 2000);
    expect(deep.budget()).toBeCloseTo(4 * plain.budget());
    deep.record(1e12, 10);
    expect(deep.budget()).toBe(DEFAULT_TILE_BUDGET);
  });

  it('counts the fixed part every draw pays apart, so tiles do not shrink until each pays mostly it', () => {
    // every draw costs 20 ms whatever its size, and the GPU does 1e5 pixel-iterations per ms besides
    const took = (cost: number) => 20 + cost / 1e5;
    const pace = new TilePace(true);
    for (let k = 0; k < 40; k++) pace.record(pace.budget(), took(pace.budget()));
    // counted whole, the fixed part would leave each tile a fifth of a target's worth of its own work
    expect(pace.budget()).toBeGreaterThan(0.9 * 1e5 * TILE_TARGET_MS);
    expect(pace.budget()).toBeLessThan(2.1 * 1e5 * TILE_TARGET_MS);
  });
});
