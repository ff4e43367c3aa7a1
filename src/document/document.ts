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
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (error) {
    return { ok: false, errors: [`not valid JSON: ${(error as Error).message}`] };
  }
  return parseDocument(json);
}

export function defaultDocument(): ChaosDocument {
  const result = parseDocument({});
  if (!result.ok) throw new Error(result.errors.join('; '));
  return result.doc;
}

export function serializeDocument(doc: ChaosDocument): string {
  return JSON.stringify(doc, null, 2);
}
