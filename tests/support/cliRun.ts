/**
 * The rlanimate command line for the tests: in this process through the function the binary
 * calls (src/cli/main.ts's run), with its exit code and what it wrote; or as the binary itself,
 * in a child process, where the test is of the binary.
 */
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { run } from '../../src/cli/main.ts';
import { repoRoot } from './helpers.ts';

export interface CliResult {
  status: number;
  stdout: string;
  stderr: string;
}

/** `rlanimate ...args` in this process: what bin/rlanimate.mjs would print and exit with. */
export async function cli(...args: string[]): Promise<CliResult> {
  let stdout = '';
  let stderr = '';
  const status = await run(
    args,
    { write: (text: string) => (stdout += text) },
    { write: (text: string) => (stderr += text) },
  );
  return { status, stdout, stderr };
}

/** `node bin/rlanimate.mjs ...args` in a child process. */
export function binary(...args: string[]): CliResult {
  const r = spawnSync('node', [join(repoRoot, 'bin/rlanimate.mjs'), ...args], {
    encoding: 'utf8',
  });
  return { status: r.status ?? -1, stdout: r.stdout, stderr: r.stderr };
}
