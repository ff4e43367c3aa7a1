import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { parseCliArgs } from '../../cli/args.ts';
import { parseVideoArgs } from '../../cli/video.ts';
import { parseDocumentJson, serializeDocument, type ParseResult } from '../../src/document/document.ts';
import { MAX_IMAGE_SIDE } from '../../src/schema/limits.ts';
import { decodeShareHash, encodeShareHash } from '../../src/document/shareUrl.ts';
import { prepareRender } from '../../src/export/prepare.ts';
import { counted, recordFaultCounts } from '../support/faultCounts.ts';
import {
  bases,
  damagedDocument,
  EXCEPTION,
  hashOfJson,
  INJECTED,
  NAMED,
  SEED,
  type ValueOf,
} from '../support/faultInputs.ts';

/**
 * The doors, fuzzed: share links, files and command lines as a hostile or unlucky user makes them. Every
 * input is either opened as a valid document or refused with messages that name the field, without an
 * exception's own text; nothing throws. Fixed seeds: a failure reproduces.
 */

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

describe('fault suite: share links', () => {
  it('a damaged document in a link opens or is refused by field', () => {
    const c = counted((doc: unknown) => checkAnswer(decodeShareHash(hashOfJson(doc)), 'link: '));
    fc.assert(fc.property(damagedDocument, c.run), { seed: SEED, numRuns: 800 });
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
