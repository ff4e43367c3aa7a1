import { z } from 'zod';

/**
 * zod as every schema here uses it, set up before any schema is built (the setting is read when a schema is
 * made): without code generation. Compiling each object schema's fast path with `new Function` on its first
 * parse costs more than all the parsing a session does (documents are small), and a page with a strict
 * content security policy forbids it anyway.
 * Modules import `z` from here, never from 'zod' (the linter says so).
 */
z.config({ jitless: true });

export { z };
