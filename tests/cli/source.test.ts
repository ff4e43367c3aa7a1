import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { isShareUrl, loadDocument } from '../../cli/source.ts';
import { defaultDocument } from '../../src/document/document.ts';
import { encodeShareHash } from '../../src/document/shareUrl.ts';

const dir = mkdtempSync(join(tmpdir(), 'chaos-cli-'));

function file(name: string, text: string): string {
  const path = join(dir, name);
  writeFileSync(path, text);
  return path;
}

describe('loading DOC', () => {
  it('reads a JSON file and fills defaults', async () => {
    const result = await loadDocument(file('ok.json', '{"keyframes":[{"fractal":{"type":"julia"}}]}'));
    expect(result.ok && result.doc.keyframes[0]!.fractal.type).toBe('julia');
    expect(result.ok && result.doc.settings.width).toBe(1280);
  });

  it('decodes a share URL', async () => {
    const doc = defaultDocument();
    doc.settings.width = 321;
    const url = `http://127.0.0.1:5173/${encodeShareHash(doc)}`;
    expect(isShareUrl(url)).toBe(true);
    const result = await loadDocument(url);
    expect(result.ok && result.doc).toEqual(doc);
  });

  it('names the file and the problem', async () => {
    expect(await loadDocument(join(dir, 'missing.json'))).toEqual({
      ok: false,
      error: `DOC: no such file ${JSON.stringify(join(dir, 'missing.json'))}`,
    });
    const bad = file('bad.json', '{"keyframes": [');
    const badResult = await loadDocument(bad);
    expect(!badResult.ok && badResult.error).toMatch(
      new RegExp(`^${bad.replace(/[.\\/]/g, '\\$&')}: not valid JSON`),
    );
    const invalid = file('invalid.json', '{"keyframes":[{"fractal":{"type":"mandelbrot","iterations":0}}]}');
    expect(await loadDocument(invalid)).toEqual({
      ok: false,
      error: `${invalid}: keyframes[0].fractal.iterations: expected an integer ≥ 1`,
    });
    expect(await loadDocument(dir)).toEqual({
      ok: false,
      error: `DOC: ${JSON.stringify(dir)} is a folder, not a document`,
    });
  });

  it('rejects a damaged link', async () => {
    const result = await loadDocument('http://127.0.0.1:5173/#doc=@@@');
    expect(!result.ok && result.error).toMatch(/^link: /);
  });
});
