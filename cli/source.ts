import { readFile } from 'node:fs/promises';
import { parseDocumentJson, type ParseResult } from '../src/document/document.ts';
import type { ChaosDocument } from '../src/document/schema.ts';
import { decodeShareHash, hasSharedDocument } from '../src/document/shareUrl.ts';

export type LoadedDocument = { ok: true; doc: ChaosDocument } | { ok: false; error: string };

/** A share link (`…#doc=…`), as opposed to a file name. */
export function isShareUrl(source: string): boolean {
  return /^[a-z][a-z0-9+.-]*:\/\//i.test(source) || (source.startsWith('#') && hasSharedDocument(source));
}

/** Reads DOC (a JSON file or a share URL) and validates it; every failure names the file or the link. */
export async function loadDocument(source: string): Promise<LoadedDocument> {
  if (isShareUrl(source)) return settle(decodeShareHash(source), '');
  let text: string;
  try {
    text = await readFile(source, 'utf8');
  } catch (error) {
    const code = (error as NodeJS.ErrnoException).code;
    if (code === 'ENOENT') return { ok: false, error: `DOC: no such file ${JSON.stringify(source)}` };
    if (code === 'EISDIR')
      return { ok: false, error: `DOC: ${JSON.stringify(source)} is a folder, not a document` };
    return { ok: false, error: `DOC: cannot read ${JSON.stringify(source)}: ${(error as Error).message}` };
  }
  return settle(parseDocumentJson(text), `${source}: `);
}

function settle(result: ParseResult, prefix: string): LoadedDocument {
  if (result.ok) return { ok: true, doc: result.doc };
  return { ok: false, error: prefix + result.errors.join('; ') };
}
