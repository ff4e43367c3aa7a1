import fc from 'fast-check';
import { deflateSync, strToU8 } from 'fflate';
import { parseDocument } from '../../src/document/document.ts';
import type { ChaosDocument } from '../../src/document/schema.ts';
import { toBase64Url } from '../../src/document/shareUrl.ts';
import { fractals } from '../../src/registry/registry.ts';

/**
 * Inputs of the fault suite, shared by its unit (tests/faults) and browser (e2e/faults) halves: hostile
 * values, documents damaged field by field, and what an acceptable refusal reads like.
 */
export const SEED = 20;

/** HTML and script a string field might smuggle into the page. */
export const INJECTED = [
  '<img src=x onerror="globalThis.__pwned=1">',
  '<script>globalThis.__pwned=1</script>',
  '"><svg onload="globalThis.__pwned=1">',
  'javascript:globalThis.__pwned=1',
];

/**
 * A message that names a field (`keyframes[0].render.center[0]: …`, `unknown field "x"`), the document as a
 * whole, or for a link, the link's own layers (base64url, deflate, JSON).
 */
export const NAMED =
  /^(?:[A-Za-z_$][\w$]*(?:\[\d+\])*(?:\.[\w$]+|\[\d+\])*: |unknown fields? "|expected a Chaos document|not valid JSON|the link |the document in the link )/;
/** The words of an exception rather than of the app. */
export const EXCEPTION =
  /TypeError|RangeError|ReferenceError|SyntaxError|Cannot read|is not a function|cannot be converted|Maximum call stack|\bat [\w.]+ \(|Unexpected (?:token|end|non-whitespace)|in JSON at position/;

export const bases: ChaosDocument[] = [
  ...fractals.ids().map((type) => {
    const parsed = parseDocument({ keyframes: [{ fractal: { type } }] });
    if (!parsed.ok) throw new Error(parsed.errors.join('; '));
    return parsed.doc;
  }),
];
{
  const three = parseDocument({ keyframes: [{}, { fractal: { type: 'julia' } }, {}] });
  if (three.ok) bases.push(three.doc);
}

/** Every path to a leaf or a container of a JSON value. */
function pathsOf(value: unknown, at: (string | number)[] = []): (string | number)[][] {
  const out = [at];
  if (Array.isArray(value)) value.forEach((v, i) => out.push(...pathsOf(v, [...at, i])));
  else if (typeof value === 'object' && value !== null)
    for (const [k, v] of Object.entries(value)) out.push(...pathsOf(v, [...at, k]));
  return out;
}

function setAt(root: unknown, path: readonly (string | number)[], leaf: unknown): unknown {
  if (path.length === 0) return leaf;
  const [head, ...rest] = path;
  if (Array.isArray(root)) {
    const copy: unknown[] = [...(root as unknown[])];
    copy[Number(head)] = setAt(copy[Number(head)], rest, leaf);
    return copy;
  }
  const copy: Record<string, unknown> =
    typeof root === 'object' && root !== null ? { ...(root as Record<string, unknown>) } : {};
  copy[String(head)] = setAt(copy[String(head)], rest, leaf);
  return copy;
}

export const hostileString = fc.oneof(
  fc.constantFrom(...INJECTED),
  fc.constantFrom('1e999999', '-1e-999999', '1e300', '9e299', 'NaN', 'Infinity', '0x10', '', ' ', '1e', '.'),
  fc.string({ maxLength: 40 }),
  fc.string({ unit: fc.constantFrom('0', '1', '9', '.', 'e', 'E', '-', '+', ' '), maxLength: 30 }),
  fc.constantFrom('mandelbrot', 'julia', 'complexPlot', 'rayMarch', 'draw', 'smooth', 'auto', 'h264'),
);

const hostileValue: fc.Arbitrary<unknown> = fc.oneof(
  { weight: 3, arbitrary: hostileString },
  { weight: 2, arbitrary: fc.double() },
  { weight: 2, arbitrary: fc.integer() },
  {
    weight: 2,
    arbitrary: fc.constantFrom(null, true, false, 0, -1, 1e308, -0, 2 ** 53, 65537, 1e9, 10_000_001),
  },
  { weight: 1, arbitrary: fc.array(hostileString, { maxLength: 3 }) },
  { weight: 1, arbitrary: fc.dictionary(hostileString, hostileString, { maxKeys: 2 }) },
  { weight: 1, arbitrary: fc.jsonValue({ maxDepth: 2 }) },
);

/** A document with one to three fields replaced (or added) by hostile values. */
export const damagedDocument = fc
  .record({
    base: fc.constantFrom(...bases),
    edits: fc.array(fc.tuple(fc.nat(), hostileValue, fc.option(hostileString, { nil: undefined })), {
      minLength: 1,
      maxLength: 3,
    }),
  })
  .map(({ base, edits }) => {
    let doc: unknown = base;
    for (const [pick, value, newKey] of edits) {
      const paths = pathsOf(doc);
      const path = paths[pick % paths.length]!;
      doc = setAt(doc, newKey === undefined ? path : [...path, newKey], value);
    }
    return doc;
  });

export type ValueOf<A> = A extends fc.Arbitrary<infer T> ? T : never;

export const hashOfJson = (value: unknown) =>
  `#doc=${toBase64Url(deflateSync(strToU8(JSON.stringify(value))))}`;
