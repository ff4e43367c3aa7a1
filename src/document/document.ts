import { formatIssues } from './errors.ts';
import { migrate } from './migrations.ts';
import { documentSchema, FORMAT, VERSION, type ChaosDocument } from './schema.ts';

export type ParseResult =
  { ok: true; doc: ChaosDocument; migratedFrom?: number } | { ok: false; errors: string[] };

/**
 * Validates anything that claims to be a document (file, URL, script) and migrates old versions. Never
 * throws: every problem comes back as a message naming the field.
 */
export function parseDocument(input: unknown): ParseResult {
  if (typeof input !== 'object' || input === null || Array.isArray(input)) {
    return { ok: false, errors: ['expected a Chaos document (a JSON object)'] };
  }
  const record = input as Record<string, unknown>;
  if (record.format !== undefined && record.format !== FORMAT) {
    return { ok: false, errors: [`format: expected "${FORMAT}", got ${JSON.stringify(record.format)}`] };
  }
  const version = record.version ?? VERSION;
  if (typeof version !== 'number' || !Number.isInteger(version) || version < 0) {
    return { ok: false, errors: ['version: expected a whole number'] };
  }
  if (version > VERSION) {
    return {
      ok: false,
      errors: [
        `version: this document was made by a newer Chaos (version ${version}); this app reads up to version ${VERSION}`,
      ],
    };
  }
  let migrated: Record<string, unknown>;
  try {
    migrated = version < VERSION ? migrate(record, version, VERSION) : record;
  } catch (error) {
    return { ok: false, errors: [(error as Error).message] };
  }
  const parsed = documentSchema.safeParse(migrated);
  if (!parsed.success) return { ok: false, errors: formatIssues(parsed.error) };
  return version < VERSION
    ? { ok: true, doc: parsed.data, migratedFrom: version }
    : { ok: true, doc: parsed.data };
}

export function parseDocumentJson(text: string): ParseResult {
  const json = parseJson(text);
  return json.ok ? parseDocument(json.value) : { ok: false, errors: [json.error] };
}

/**
 * JSON.parse with its failure in the app's words: where the text stops being JSON (line and column, where
 * the engine gives a position), not the engine's own message.
 */
export function parseJson(text: string): { ok: true; value: unknown } | { ok: false; error: string } {
  try {
    return { ok: true, value: JSON.parse(text) };
  } catch (error) {
    if (text.trim() === '') return { ok: false, error: 'not valid JSON: the text is empty' };
    const at = /position (\d+)/.exec(error instanceof Error ? error.message : '')?.[1];
    if (at === undefined || Number(at) >= text.length)
      return { ok: false, error: 'not valid JSON: the text is damaged or cut short' };
    const before = text.slice(0, Number(at));
    const line = before.split('\n').length;
    const column = Number(at) - before.lastIndexOf('\n');
    return { ok: false, error: `not valid JSON: unexpected text at line ${line}, column ${column}` };
  }
}

export function defaultDocument(): ChaosDocument {
  const result = parseDocument({});
  if (!result.ok) throw new Error(result.errors.join('; '));
  return result.doc;
}

export function serializeDocument(doc: ChaosDocument): string {
  return JSON.stringify(doc, null, 2);
}
