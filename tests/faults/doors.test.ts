import fc from 'fast-check';
import { deflateSync, strToU8 } from 'fflate';
import { describe, expect, it } from 'vitest';
import { parseCliArgs } from '../../cli/args.ts';
import { parseVideoArgs } from '../../cli/video.ts';
import {
  parseDocument,
  parseDocumentJson,
  serializeDocument,
  type ParseResult,
} from '../../src/document/document.ts';
import { MAX_IMAGE_SIDE } from '../../src/document/limits.ts';
import type { ChaosDocument } from '../../src/document/schema.ts';
import { decodeShareHash, encodeShareHash, toBase64Url } from '../../src/document/shareUrl.ts';
import { prepareRender } from '../../src/export/prepare.ts';
import { fractals } from '../../src/plugins/registry.ts';
import { counted, recordFaultCounts } from '../support/faultCounts.ts';

/**
 * The doors, fuzzed: share links, files and command lines as a hostile or unlucky user makes them. Every
 * input is either opened as a valid document or refused with messages that name the field, without an
 * exception's own text; nothing throws. Fixed seeds: a failure reproduces.
 */
const SEED = 20;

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
const NAMED =
  /^(?:[A-Za-z_$][\w$]*(?:\[\d+\])*(?:\.[\w$]+|\[\d+\])*: |unknown fields? "|expected a Chaos document|not valid JSON|the link |the document in the link )/;
/** The words of an exception rather than of the app. */
const EXCEPTION =
  /TypeError|RangeError|ReferenceError|SyntaxError|Cannot read|is not a function|cannot be converted|Maximum call stack|\bat [\w.]+ \(/;

const bases: ChaosDocument[] = [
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

const hostileString = fc.oneof(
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
const damagedDocument = fc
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

/** What every door must answer: a usable document, or field-named messages with no exception text. */
function checkAnswer(result: ParseResult, prefix = ''): void {
  if (result.ok) {
    // a document that opens also renders, or is refused by the same checks the page and the CLI make
    const again = parseDocumentJson(serializeDocument(result.doc));
    expect(again).toEqual({ ok: true, doc: result.doc });
    const prepared = prepareRender(result.doc);
    if (!prepared.ok) expect(prepared.error).not.toMatch(EXCEPTION);
    return;
  }
  expect(result.errors.length).toBeGreaterThan(0);
  for (const message of result.errors) {
    expect(message.startsWith(prefix)).toBe(true);
    expect(message.slice(prefix.length)).toMatch(NAMED);
    expect(message).not.toMatch(EXCEPTION);
  }
}

type ValueOf<A> = A extends fc.Arbitrary<infer T> ? T : never;

const hashOfJson = (value: unknown) => `#doc=${toBase64Url(deflateSync(strToU8(JSON.stringify(value))))}`;

describe('fault suite: share links', () => {
  it('a damaged document in a link opens or is refused by field', () => {
    const c = counted((doc: unknown) => checkAnswer(decodeShareHash(hashOfJson(doc)), 'link: '));
    fc.assert(fc.property(damagedDocument, c.run), { seed: SEED, numRuns: 1500 });
    recordFaultCounts('share-documents', {
      door: 'share link',
      cases: 'documents with hostile fields',
      tried: c.tried(),
      passed: c.passed(),
      seed: SEED,
    });
  });

  it('damaged bytes of a link are refused as damaged, never thrown', () => {
    const valid = bases.map((doc) => encodeShareHash(doc).slice('#doc='.length));
    const damage = fc.record({
      payload: fc.constantFrom(...valid),
      kind: fc.constantFrom('cut', 'flip', 'insert', 'append', 'replace'),
      at: fc.nat(),
      text: fc.string({ maxLength: 12 }),
    });
    const c = counted(({ payload, kind, at, text }: ValueOf<typeof damage>) => {
      const i = at % (payload.length + 1);
      const damaged =
        kind === 'cut'
          ? payload.slice(0, i)
          : kind === 'flip'
            ? payload.slice(0, i) + (payload[i] === 'A' ? 'B' : 'A') + payload.slice(i + 1)
            : kind === 'insert'
              ? payload.slice(0, i) + text + payload.slice(i)
              : kind === 'append'
                ? payload + text
                : text;
      const result = decodeShareHash(`#doc=${damaged}`);
      if (!result.ok) for (const m of result.errors) expect(m).toMatch(/^link: /);
      checkAnswer(result, 'link: ');
    });
    fc.assert(fc.property(damage, c.run), { seed: SEED, numRuns: 1500 });
    recordFaultCounts('share-bytes', {
      door: 'share link',
      cases: 'damaged payloads',
      tried: c.tried(),
      passed: c.passed(),
      seed: SEED,
    });
  });
});

describe('fault suite: files', () => {
  it('a damaged file opens or is refused by field', () => {
    const file = fc.record({
      doc: damagedDocument,
      cut: fc.option(fc.nat(), { nil: undefined }),
      noise: fc.option(fc.string({ maxLength: 8 }), { nil: undefined }),
    });
    const c = counted(({ doc, cut, noise }: ValueOf<typeof file>) => {
      let text = JSON.stringify(doc, null, 2);
      if (cut !== undefined) text = text.slice(0, cut % (text.length + 1));
      if (noise !== undefined) text = noise + text;
      checkAnswer(parseDocumentJson(text));
    });
    fc.assert(fc.property(file, c.run), { seed: SEED, numRuns: 1500 });
    recordFaultCounts('files', {
      door: 'file',
      cases: 'damaged and hostile JSON files',
      tried: c.tried(),
      passed: c.passed(),
      seed: SEED,
    });
  });
});

const FLAGS = [
  '--out',
  '-o',
  '--raw',
  '--width',
  '--height',
  '--precision',
  '--backend',
  '--keyframe',
  '--help',
  '-h',
  '--encoder',
  '--colour',
  '-x',
  '--',
  '-',
  '--=',
];
const VALUES = [
  'a.json',
  'x.png',
  'x.svg',
  'x.jpg',
  '/proc/nope/x.png',
  '-5',
  '0',
  '1e9',
  '65537',
  '12.5',
  'wide',
  '',
  'webgl2',
  'metal',
  ...INJECTED,
];

/** A message that names its argument first, in the command line's own words. */
const NAMES_ARGUMENT = /^(?:-{1,2}[^:\s]*: |missing DOC|expected one DOC|could not read the arguments)/;
const PARSER_WORDS = /To specify|Did you forget|argument is ambiguous|Unknown option/;

describe('fault suite: command line', () => {
  it('every bad argument list gets one message naming the argument', () => {
    const argv = fc.array(
      fc.oneof(fc.constantFrom(...FLAGS), fc.constantFrom(...VALUES), fc.string({ maxLength: 10 })),
      { maxLength: 8 },
    );
    const c = counted((args: string[], video: boolean) => {
      const full = video ? ['--video', 'out.mp4', ...args] : args;
      const parsed = video ? parseVideoArgs(full) : parseCliArgs(full);
      if (!parsed.ok) {
        expect(parsed.error).toMatch(NAMES_ARGUMENT);
        expect(parsed.error).not.toMatch(PARSER_WORDS);
        expect(parsed.error).not.toMatch(EXCEPTION);
      } else if ('args' in parsed) {
        const size = 'options' in parsed.args ? parsed.args.options : parsed.args;
        for (const side of [size.width, size.height])
          if (side !== undefined) expect(side >= 1 && side <= MAX_IMAGE_SIDE).toBe(true);
      }
    });
    fc.assert(fc.property(argv, fc.boolean(), c.run), { seed: SEED, numRuns: 3000 });
    recordFaultCounts('cli-arguments', {
      door: 'command line',
      cases: 'argument lists',
      tried: c.tried(),
      passed: c.passed(),
      seed: SEED,
    });
  });
});
