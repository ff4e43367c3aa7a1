import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseDocumentJson } from '../../src/document/document.ts';
import { MIGRATIONS } from '../../src/document/migrations.ts';
import { VERSION } from '../../src/document/schema.ts';

describe('migrations', () => {
  it('are numbered 1, 2, … up to the current version', () => {
    expect(MIGRATIONS.map((m) => m.version)).toEqual(Array.from({ length: VERSION }, (_, k) => k + 1));
  });

  it('load a version 0 document', () => {
    const result = parseDocumentJson(
      readFileSync(new URL('../fixtures/v0.chaos.json', import.meta.url), 'utf8'),
    );
    expect(result.ok).toBe(true);
    if (!result.ok) return;
    expect(result.migratedFrom).toBe(0);
    expect(result.doc.settings).toMatchObject({ width: 800, height: 600 });
    const [keyframe] = result.doc.keyframes;
    expect(keyframe!.fractal).toMatchObject({ type: 'julia', c: [-0.4, 0.6], iterations: 300 });
    expect(keyframe!.render).toMatchObject({ center: ['0.1', '-0.2'], scale: '1.25' });
    expect(keyframe!.shader).toMatchObject({ type: 'smooth', palette: 'fire' });
  });
});
