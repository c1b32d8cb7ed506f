import { availableParallelism } from 'node:os';
import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    include: ['tests/ts/**/*.test.ts', 'tests/browser/**/*.test.ts'],
    globalSetup: ['tests/globalSetup.ts'],
    testTimeout: 30_000,
    // Many files wait on a child process or on Chromium: at least two workers, even where
    // vitest's default (one core fewer than the machine has) would leave one.
    maxWorkers: Math.max(2, availableParallelism() - 1),
  },
});
