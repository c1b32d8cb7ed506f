import { strictNumber } from './strictNumber.ts';
import { readFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { fuzzImporter, summarizeFuzz } from '../import/fuzz.ts';
import { canonicalRig } from '../rig/index.ts';
import { UsageError } from './errors.ts';
import type { CommandResult } from './result.ts';

export const fuzzUsage = 'rlanimate fuzz FILE [--cases 1000] [--seed 1] [--json]';

/** Mutates FILE `cases` times and imports each copy; exit 1 on any unclear or slow case. */
export async function fuzzCommand(argv: string[]): Promise<CommandResult> {
  const { values, positionals } = parseArgs({
    args: argv,
    options: {
      cases: { type: 'string', default: '1000' },
      seed: { type: 'string', default: '1' },
      json: { type: 'boolean', default: false },
    },
    allowPositionals: true,
    strict: true,
  });
  if (positionals.length !== 1) throw new UsageError(`usage: ${fuzzUsage}`);
  const cases = strictNumber(values.cases),
    seed = strictNumber(values.seed);
  if (!Number.isInteger(cases) || cases < 1)
    throw new UsageError(`--cases must be a positive integer, not '${values.cases}'`);
  if (!Number.isInteger(seed) || seed < 0)
    throw new UsageError(`--seed must be a non-negative integer, not '${values.seed}'`);
  let bytes: Uint8Array;
  try {
    bytes = new Uint8Array(readFileSync(positionals[0]));
  } catch (e) {
    throw new UsageError(`cannot read ${positionals[0]} (${(e as NodeJS.ErrnoException).code})`);
  }
  const file = positionals[0];
  const results = await fuzzImporter(canonicalRig, bytes, cases, seed, { file });
  const s = summarizeFuzz(results);
  const code = s.unclear.length || s.overTimeLimit.length ? 1 : 0;
  if (values.json) return { output: JSON.stringify({ file: positionals[0], seed, ...s }), code };
  const lines = [
    `${s.cases} mutated copies of ${positionals[0]} (seed ${seed}): ${s.imported} imported, ${s.rejected} rejected with a clear message, ${s.unclear.length} unclear, ${s.overTimeLimit.length} over 5 s`,
    `slowest: ${s.slowestMs.toFixed(0)} ms (${s.slowest})`,
    'rejections by message:',
    ...Object.entries(s.messages).map(([m, n]) => `  ${String(n).padStart(5)}  ${m}`),
    ...s.unclear.map(
      (u) => `UNCLEAR case ${u.index} (${u.mutation}; ${u.unclear}): ${file}: ${u.message}`,
    ),
  ];
  return { output: lines.join('\n'), code };
}
