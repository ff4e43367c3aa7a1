import { deflateSync, strToU8 } from 'fflate';
import { describe, expect, it } from 'vitest';
import { defaultDocument } from '../../src/document/document.ts';
import { setParam } from '../../src/document/commands.ts';
import {
  decodeShareHash,
  encodeShareHash,
  fromBase64Url,
  hasSharedDocument,
  toBase64Url,
} from '../../src/document/shareUrl.ts';

const hashOf = (value: unknown) => `#doc=${toBase64Url(deflateSync(strToU8(JSON.stringify(value))))}`;

describe('share URL', () => {
  it('round-trips a document through the hash', () => {
    const doc = setParam(0, 'fractal', 'iterations', 321).apply(defaultDocument());
    const hash = encodeShareHash(doc);
    expect(hash).toMatch(/^#doc=[A-Za-z0-9_-]+$/);
    const back = decodeShareHash(hash);
    expect(back).toEqual({ ok: true, doc });
    expect(decodeShareHash(`https://example.org/chaos/${hash}`)).toEqual({ ok: true, doc });
    expect(hasSharedDocument(hash)).toBe(true);
    expect(hasSharedDocument('#other=1')).toBe(false);
  });

  it('round-trips arbitrary bytes through base64url', () => {
    const bytes = Uint8Array.from({ length: 70000 }, (_, i) => (i * 7919) & 255);
    expect(fromBase64Url(toBase64Url(bytes))).toEqual(bytes);
    expect(fromBase64Url('a+b/')).toBeUndefined();
    expect(fromBase64Url('abcde')).toBeUndefined();
  });

  it('names the problem of a damaged, tampered or newer link', () => {
    const hash = encodeShareHash(defaultDocument());
    expect(decodeShareHash('#nothing')).toEqual({
      ok: false,
      errors: [expect.stringMatching(/carries no document/)],
    });
    expect(decodeShareHash('#doc=%%%')).toEqual({
      ok: false,
      errors: [expect.stringMatching(/not base64url/)],
    });
    const cut = hash.slice(0, Math.floor(hash.length / 2));
    expect(decodeShareHash(cut)).toEqual({ ok: false, errors: [expect.stringMatching(/damaged/)] });
    expect(decodeShareHash(hashOf({ version: 99 }))).toEqual({
      ok: false,
      errors: [expect.stringMatching(/^link: version: .*newer Chaos/)],
    });
    const tampered = decodeShareHash(
      hashOf({ keyframes: [{ fractal: { type: 'mandelbrot', iterations: -5 } }] }),
    );
    expect(tampered.ok).toBe(false);
    if (!tampered.ok)
      expect(tampered.errors[0]).toMatch(
        /^link: keyframes\[0\]\.fractal\.iterations: expected an integer ≥ 1/,
      );
    const notJson = `#doc=${toBase64Url(deflateSync(strToU8('{oops')))}`;
    expect(decodeShareHash(notJson)).toEqual({
      ok: false,
      errors: [expect.stringMatching(/not valid JSON/)],
    });
  });
});
