import js from '@eslint/js';
import tseslint from 'typescript-eslint';

/** A module of src/ behind the package's entries (src/index.ts, tools.ts, node.ts, worker.ts). */
const DEEP_IMPORT = '(^|[/])src[/](?!(index|tools|node|worker)[.]ts$)';
const ENTRIES_ONLY =
  "Import from the package's entries: src/index.ts ('rlanimate'), src/tools.ts ('rlanimate/tools'), src/node.ts ('rlanimate/node') or src/worker.ts ('rlanimate/worker').";

export default tseslint.config(
  {
    ignores: ['dist', 'node_modules', '.venv', 'coverage', 'public', 'training', 'data', 'reports'],
  },
  js.configs.recommended,
  ...tseslint.configs.recommended,
  {
    languageOptions: {
      globals: { process: 'readonly', console: 'readonly', URL: 'readonly' },
    },
    rules: {
      '@typescript-eslint/no-unused-vars': ['error', { argsIgnorePattern: '^_' }],
    },
  },
  {
    // The demo is one user of the package: it imports the package's entries (src/index.ts,
    // src/tools.ts, src/node.ts, src/worker.ts), never a module behind them, so an embedder can
    // do all it does.
    files: ['web/**/*.ts'],
    rules: {
      'no-restricted-imports': [
        'error',
        {
          patterns: [{ regex: DEEP_IMPORT, message: ENTRIES_ONLY }],
        },
      ],
      'no-restricted-syntax': [
        'error',
        // no-restricted-imports leaves out import(): the same rule for it.
        { selector: `ImportExpression > Literal[value=/${DEEP_IMPORT}/]`, message: ENTRIES_ONLY },
      ],
    },
  },
  {
    // Fixture JSON is untyped by nature; the tests check its shape as they read it.
    files: ['tests/**/*.ts'],
    rules: { '@typescript-eslint/no-explicit-any': 'off' },
  },
);
