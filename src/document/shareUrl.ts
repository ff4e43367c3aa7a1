import { deflateSync, Inflate, strFromU8, strToU8 } from 'fflate';
import { parseDocument, type ParseResult } from './document.ts';
import type { ChaosDocument } from './schema.ts';

/**
 * Share links carry the whole document in the URL hash: `#doc=<base64url(deflate(JSON))>`. The JSON holds
 * the document's own `version`, so an old link migrates and a newer one is refused by `parseDocument`.
 */
export const SHARE_PARAM = 'doc';

/** Longest accepted payload and inflated size: a link is a few hundred bytes; this only stops abuse. */
const MAX_PAYLOAD = 1 << 20;
const MAX_JSON = 8 << 20;

export function encodeShareHash(doc: ChaosDocument): string {
  return `#${SHARE_PARAM}=${toBase64Url(deflateSync(strToU8(JSON.stringify(doc)), { level: 9 }))}`;
}

/** The `doc` payload of a hash (`#doc=…`, `doc=…`, or a whole URL), or undefined when it has none. */
export function sharePayload(hashOrUrl: string): string | undefined {
  const at = hashOrUrl.indexOf('#');
  const hash = at >= 0 ? hashOrUrl.slice(at + 1) : hashOrUrl;
  for (const part of hash.split('&')) {
    const eq = part.indexOf('=');
    if (eq >= 0 && part.slice(0, eq) === SHARE_PARAM) return part.slice(eq + 1);
  }
  return undefined;
}

export function hasSharedDocument(hashOrUrl: string): boolean {
  return sharePayload(hashOrUrl) !== undefined;
}

/** Decodes and validates a share hash; every failure is a message saying what is wrong with the link. */
export function decodeShareHash(hashOrUrl: string): ParseResult {
  const payload = sharePayload(hashOrUrl);
  if (payload === undefined) return fail(`the link carries no document (expected #${SHARE_PARAM}=…)`);
  if (payload.length > MAX_PAYLOAD)
    return fail(`the document in the link is too long (over ${MAX_PAYLOAD >> 20} MiB of text)`);
  const bytes = fromBase64Url(payload);
  if (!bytes || bytes.length === 0) return fail('the document in the link is damaged (not base64url text)');
  const unpacked = inflateCapped(bytes);
  if (unpacked === 'too large')
    return fail(`the document in the link is too large (over ${MAX_JSON >> 20} MiB unpacked)`);
  if (unpacked === undefined)
    return fail('the document in the link is damaged (its compressed data does not unpack)');
  // Deflate data ends itself: if it still unpacks without its last byte, that byte was never part of it.
  if (bytes.length > 1 && inflateCapped(bytes.subarray(0, bytes.length - 1)) !== undefined)
    return fail('the document in the link is damaged (extra data follows its end)');
  const json = unpacked;
  let text: string;
  try {
    text = strFromU8(json);
  } catch {
    return fail('the document in the link is damaged (not UTF-8 text)');
  }
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch {
    return fail('the document in the link is damaged (its text is not valid JSON)');
  }
  const parsed = parseDocument(value);
  if (parsed.ok) return parsed;
  return { ok: false, errors: parsed.errors.map((message) => `link: ${message}`) };
}

function fail(message: string): ParseResult {
  return { ok: false, errors: [`link: ${message}`] };
}

/** The inflated bytes; 'too large' past MAX_JSON (stopping there, so a bomb costs little); else undefined. */
function inflateCapped(bytes: Uint8Array): Uint8Array | 'too large' | undefined {
  const chunks: Uint8Array[] = [];
  let total = 0;
  const tooLarge = new Error('too large');
  const inflate = new Inflate((chunk) => {
    total += chunk.length;
    if (total > MAX_JSON) throw tooLarge;
    chunks.push(chunk);
  });
  try {
    inflate.push(bytes, true);
  } catch (error) {
    return error === tooLarge ? 'too large' : undefined;
  }
  if (total === 0) return undefined;
  const out = new Uint8Array(total);
  let at = 0;
  for (const chunk of chunks) {
    out.set(chunk, at);
    at += chunk.length;
  }
  return out;
}

export function toBase64Url(bytes: Uint8Array): string {
  let binary = '';
  for (let i = 0; i < bytes.length; i += 0x8000)
    binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

export function fromBase64Url(text: string): Uint8Array | undefined {
  if (!/^[A-Za-z0-9_-]*$/.test(text) || text.length % 4 === 1) return undefined;
  const padded = text.replace(/-/g, '+').replace(/_/g, '/') + '='.repeat((4 - (text.length % 4)) % 4);
  try {
    const binary = atob(padded);
    const out = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; i++) out[i] = binary.charCodeAt(i);
    return out;
  } catch {
    return undefined;
  }
}
