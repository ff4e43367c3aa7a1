import { deflateSync, strToU8 } from 'fflate';
import { describe, expect, it } from 'vitest';
import { addKeyframe, deleteKeyframe, duplicateKeyframe } from '../../src/document/commands.ts';
import { defaultDocument, parseDocument, parseDocumentJson } from '../../src/document/document.ts';
import {
  MAX_DECIMAL_DIGITS,
  MAX_DECIMAL_EXPONENT,
  MAX_KEYFRAMES,
  MIN_DECIMAL_EXPONENT,
  MIN_DIGIT_EXPONENT,
} from '../../src/schema/limits.ts';
import { interpolateKeyframes } from '../../src/document/animation/keyframes.ts';
import { decodeShareHash, encodeShareHash, toBase64Url } from '../../src/document/shareUrl.ts';
import { pixelGeometry } from '../../src/precision/pipeline/view.ts';

function errorsOf(input: unknown): string[] {
  const result = parseDocument(input);
  if (result.ok) throw new Error('expected the document to be rejected');
  return result.errors;
}

const withCenter = (center: unknown, scale: unknown = '2.5') => ({
  keyframes: [{ render: { method: 'complexPlot', center, scale } }],
});

const hashOfBytes = (bytes: Uint8Array) => `#doc=${toBase64Url(bytes)}`;

describe('stated limits at the door', () => {
  it('refuses a coordinate too large for the renderers, naming the field and the supported range', () => {
    const [message] = errorsOf(withCenter(['1e999999', '0']));
    expect(message).toMatch(/^keyframes\[0\]\.render\.center\[0\]: "1e999999" is too large; supported: /);
    expect(message).toContain(`a magnitude below 1e${MAX_DECIMAL_EXPONENT}`);
    expect(errorsOf(withCenter(['0', `-1e${MAX_DECIMAL_EXPONENT}`]))[0]).toMatch(
      /^keyframes\[0\]\.render\.center\[1\]: .* is too large/,
    );
    // a number is held to the same range as a string (1e308 is a finite double, yet past the range)
    expect(errorsOf(withCenter([1e308, '0']))[0]).toMatch(
      /^keyframes\[0\]\.render\.center\[0\]: "1e\+308" is too large/,
    );
    expect(errorsOf(withCenter(['0', '0'], `1e${MIN_DECIMAL_EXPONENT - 1}`))[0]).toMatch(
      /^keyframes\[0\]\.render\.scale: "1e-5001" is too small; supported: from 1e-5000 to below 1e300$/,
    );
  });

  it('refuses megabytes of digits at once, and more significant digits than stated', () => {
    const [huge] = errorsOf(withCenter(['1'.repeat(5_000_000), '0']));
    expect(huge).toBe(
      `keyframes[0].render.center[0]: expected at most ${MAX_DECIMAL_DIGITS} digits, got a text of 5000000 characters`,
    );
    const [many] = errorsOf(withCenter([`0.${'7'.repeat(MAX_DECIMAL_DIGITS + 1)}`, '0']));
    expect(many).toMatch(
      new RegExp(
        `^keyframes\\[0\\]\\.render\\.center\\[0\\]: expected at most ${MAX_DECIMAL_DIGITS} significant digits`,
      ),
    );
  });

  it('accepts the edges of the range, and the deep view there has a finite orbit precision', () => {
    const center = [
      `-1.${'7'.repeat(-MIN_DIGIT_EXPONENT)}`,
      `9.${'9'.repeat(MAX_DECIMAL_DIGITS - 1)}e${MAX_DECIMAL_EXPONENT - 1}`,
    ];
    const scale = `1e${MIN_DECIMAL_EXPONENT}`;
    const parsed = parseDocument(withCenter(center, scale));
    expect(parsed.ok).toBe(true);
    const g = pixelGeometry({ center: center as [string, string], scale, rotation: 0, width: 8, height: 8 });
    expect(Number.isFinite(g.bits)).toBe(true);
    expect(Number.isFinite(g.exp)).toBe(true);
    expect(parseDocument(withCenter(['0e999999', '-0.000'])).ok).toBe(true);
    expect(errorsOf(withCenter([`1.${'0'.repeat(-MIN_DIGIT_EXPONENT)}1`, '0']))[0]).toMatch(
      new RegExp(
        `^keyframes\\[0\\]\\.render\\.center\\[0\\]: .* has digits finer than 1e${MIN_DIGIT_EXPONENT}`,
      ),
    );
  });

  it('keeps every frame between two keyframes at the edges inside the range', () => {
    const edge = parseDocument({
      keyframes: [
        {
          render: {
            method: 'complexPlot',
            center: [`-1.${'3'.repeat(-MIN_DIGIT_EXPONENT)}`, '0'],
            scale: `1e${MIN_DECIMAL_EXPONENT}`,
          },
        },
        {
          render: {
            method: 'complexPlot',
            center: [`9.${'9'.repeat(MAX_DECIMAL_DIGITS - 1)}e${MAX_DECIMAL_EXPONENT - 1}`, '-7e-4990'],
            scale: '3e-4990',
          },
        },
      ],
    });
    if (!edge.ok) throw new Error(edge.errors.join('; '));
    for (const position of [0.001, 0.37, 0.5, 0.999]) {
      const frame = interpolateKeyframes(edge.doc.keyframes, position);
      const again = parseDocument({ keyframes: [frame] });
      expect(again.ok ? [] : again.errors.map((m) => m.slice(0, 200))).toEqual([]);
    }
  });

  it('states the keyframe limit and counts before parsing any keyframe', () => {
    const keyframe = defaultDocument().keyframes[0]!;
    const many = Array.from({ length: 20_000 }, () => ({ ...keyframe, shader: 'not even a shader' }));
    expect(errorsOf({ keyframes: many })).toEqual([
      `keyframes: expected at most ${MAX_KEYFRAMES} keyframes, got 20000`,
    ]);
    const most = Array.from({ length: MAX_KEYFRAMES }, () => keyframe);
    const parsed = parseDocument({ keyframes: most });
    expect(parsed.ok && parsed.doc.keyframes.length).toBe(MAX_KEYFRAMES);
  });

  it('holds edits to the keyframe limit, so the autosave can always be opened again', () => {
    const most = parseDocument({ keyframes: Array.from({ length: MAX_KEYFRAMES }, () => ({})) });
    if (!most.ok) throw new Error(most.errors.join('; '));
    const full = `keyframes: a document holds at most ${MAX_KEYFRAMES} keyframes`;
    expect(() => duplicateKeyframe(3).apply(most.doc)).toThrow(full);
    expect(() => addKeyframe(0, {}).apply(most.doc)).toThrow(full);
    const fewer = deleteKeyframe(0).apply(most.doc);
    expect(duplicateKeyframe(0).apply(fewer).keyframes).toHaveLength(MAX_KEYFRAMES);
  });

  it('names a render method the fractal cannot use rather than its unknown fields', () => {
    expect(
      errorsOf({
        keyframes: [
          {
            fractal: { type: 'mandelbrot' },
            render: { method: 'rayMarch', center: ['0', '0'], scale: '2' },
          },
        ],
      }),
    ).toEqual(['keyframes[0].render.method: mandelbrot cannot be rendered with rayMarch; use complexPlot']);
    // an unknown method is still named as unknown
    expect(errorsOf({ keyframes: [{ render: { method: 'paint' } }] })[0]).toMatch(
      /^keyframes\[0\]\.render\.method: unknown render method "paint"/,
    );
  });
});

describe('messages in the words of the app', () => {
  it('says where a file stops being JSON, not what the engine threw', () => {
    expect(parseDocumentJson('{oops')).toEqual({
      ok: false,
      errors: ['not valid JSON: unexpected text at line 1, column 2'],
    });
    expect(parseDocumentJson('{\n  "keyframes" 1}')).toEqual({
      ok: false,
      errors: ['not valid JSON: unexpected text at line 2, column 15'],
    });
    expect(parseDocumentJson('{"a":')).toEqual({
      ok: false,
      errors: ['not valid JSON: the text is damaged or cut short'],
    });
    expect(parseDocumentJson('  ')).toEqual({ ok: false, errors: ['not valid JSON: the text is empty'] });
  });
});

describe('share link payloads', () => {
  it('refuses data after the end of the compressed document', () => {
    const good = deflateSync(strToU8(JSON.stringify(defaultDocument())));
    expect(decodeShareHash(hashOfBytes(good)).ok).toBe(true);
    for (const junk of [[0], [1, 2, 3], [...good]]) {
      expect(decodeShareHash(hashOfBytes(Uint8Array.from([...good, ...junk])))).toEqual({
        ok: false,
        errors: ['link: the document in the link is damaged (extra data follows its end)'],
      });
    }
    const hash = encodeShareHash(defaultDocument());
    expect(decodeShareHash(hash).ok).toBe(true);
  });

  it('calls a compression bomb too large, not damaged', () => {
    const bomb = deflateSync(new Uint8Array(16 << 20).fill(32), { level: 1 });
    expect(bomb.length).toBeLessThan(1 << 20);
    expect(decodeShareHash(hashOfBytes(bomb))).toEqual({
      ok: false,
      errors: ['link: the document in the link is too large (over 8 MiB unpacked)'],
    });
  });
});
