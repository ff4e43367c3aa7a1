import { describe, expect, it } from 'vitest';
import { PreviewSize } from '../../src/ui/previewSize.ts';

describe('preview size', () => {
  const full = { width: 1200, height: 800 };

  it('coarsens one level after a slow preview and refines one after a fast one', () => {
    const preview = new PreviewSize();
    expect(preview.of(full)).toEqual({ width: 300, height: 200 });
    preview.record(100);
    expect(preview.of(full)).toEqual({ width: 200, height: 133 });
    preview.record(5);
    preview.record(5);
    expect(preview.of(full)).toEqual({ width: 400, height: 267 });
  });

  it('holds inside the dead band around its target time', () => {
    const preview = new PreviewSize();
    preview.record(30);
    expect(preview.of(full)).toEqual({ width: 300, height: 200 });
  });
});
