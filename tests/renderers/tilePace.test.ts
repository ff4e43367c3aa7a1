import { afterEach, describe, expect, it } from 'vitest';
import {
  pacedTileBudget,
  recordTileTime,
  resetTilePace,
  TILE_TARGET_MS,
} from '../../src/renderers/tilePace.ts';
import { DEFAULT_TILE_BUDGET } from '../../src/renderers/tiles.ts';

describe('tile pace', () => {
  afterEach(() => resetTilePace());

  it('starts at the watchdog budget and never exceeds it', () => {
    expect(pacedTileBudget()).toBe(DEFAULT_TILE_BUDGET);
    recordTileTime(DEFAULT_TILE_BUDGET * 100, 5); // a very fast GPU
    expect(pacedTileBudget()).toBe(DEFAULT_TILE_BUDGET);
  });

  it('shrinks tiles at once to the measured speed, so a tile takes about the target time', () => {
    // a tile of 1e8 pixel-iterations took 2 s: 5e4 per ms
    recordTileTime(1e8, 2000);
    expect(pacedTileBudget()).toBeCloseTo(5e4 * TILE_TARGET_MS);
  });

  it('grows them back gently when tiles get quick, and ignores tiles too short to time', () => {
    recordTileTime(1e8, 2000);
    const slow = pacedTileBudget();
    recordTileTime(1e8, 200); // ten times quicker
    const after = pacedTileBudget();
    expect(after).toBeGreaterThan(slow);
    expect(after).toBeLessThan(10 * slow * 0.5);
    recordTileTime(1e9, 1);
    expect(pacedTileBudget()).toBe(after);
  });
});
