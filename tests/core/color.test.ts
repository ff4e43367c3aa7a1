import { describe, expect, it } from 'vitest';
import { HEX_COLOR, hexToRgb, oklabToSrgb, rgbToHex, srgbToOklab } from '../../src/core/color.ts';

describe('colors', () => {
  it('OKLab round-trips sRGB', () => {
    for (const rgb of [
      [1, 0, 0],
      [0.2, 0.7, 0.1],
      [0, 0, 1],
    ] as [number, number, number][]) {
      oklabToSrgb(srgbToOklab(rgb)).forEach((c, i) => expect(c).toBeCloseTo(rgb[i]!, 6));
    }
  });

  it('hex notation reads and writes channels, clamping out-of-range ones', () => {
    expect(hexToRgb('#ff8000')).toEqual([1, 128 / 255, 0]);
    expect(rgbToHex([1, 128 / 255, 0])).toBe('#ff8000');
    expect(rgbToHex([1.5, -0.2, 0.5])).toBe('#ff0080');
    expect(HEX_COLOR.test('#A0b1C2')).toBe(true);
    expect(HEX_COLOR.test('#abc')).toBe(false);
  });
});
