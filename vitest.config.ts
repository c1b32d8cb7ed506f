import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    include: ['tests/ts/**/*.test.ts', 'tests/browser/**/*.test.ts'],
    testTimeout: 30_000,
  },
});
