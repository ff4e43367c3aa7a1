import js from '@eslint/js';
import tseslint from 'typescript-eslint';
import globals from 'globals';

export default tseslint.config(
  { ignores: ['dist/', 'dist-*/', 'node_modules/', 'test-results/', 'playwright-report/', 'public/'] },
  js.configs.recommended,
  ...tseslint.configs.strict,
  {
    languageOptions: { globals: { ...globals.browser, ...globals.node } },
    rules: {
      '@typescript-eslint/no-explicit-any': 'error',
      '@typescript-eslint/no-non-null-assertion': 'off',
      '@typescript-eslint/no-unused-vars': ['error', { argsIgnorePattern: '^_' }],
      // zod is set up once before any schema is built (src/schema/zod.ts)
      'no-restricted-imports': [
        'error',
        {
          paths: [{ name: 'zod', message: "import { z } from 'src/schema/zod.ts', which sets zod up first" }],
          patterns: [{ group: ['zod/*'], message: "import { z } from 'src/schema/zod.ts'" }],
        },
      ],
    },
  },
  { files: ['src/schema/zod.ts'], rules: { 'no-restricted-imports': 'off' } },
);
