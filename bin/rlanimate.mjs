#!/usr/bin/env node
// The `rlanimate` command. The package runs its built command line (dist/lib/cli.js); a checkout
// of the repository, which has the TypeScript sources beside bin/, runs those through tsx (a
// development dependency), so that it never runs a build older than its sources.
import { existsSync } from 'node:fs';

const sources = new URL('../src/cli/main.ts', import.meta.url);
const built = new URL('../dist/lib/cli.js', import.meta.url);

async function commandLine() {
  if (!existsSync(sources)) {
    if (!existsSync(built))
      throw new Error(`${built.pathname} is missing: build the package (npm run build:lib)`);
    return import(built.href);
  }
  let tsx;
  try {
    tsx = await import('tsx/esm/api');
  } catch {
    throw new Error('this checkout runs its TypeScript sources through tsx: install it (npm ci)');
  }
  tsx.register();
  return import(sources.href);
}

let run;
try {
  ({ run } = await commandLine());
} catch (e) {
  process.stderr.write(`rlanimate: ${e.message}\n`);
  process.exit(2);
}
process.exitCode = await run(process.argv.slice(2));
