import { writeFileSync } from 'node:fs';

/**
 * Writes a generated fixture as JSON, formatted as the repository's prettier settings would format it (the
 * lint step checks every JSON file).
 */
export async function writeJsonFixture(file: string, value: unknown): Promise<void> {
  const prettier = await import('prettier');
  const options = (await prettier.resolveConfig(file)) ?? {};
  writeFileSync(file, await prettier.format(JSON.stringify(value), { ...options, parser: 'json' }));
}
