import { parseArgs } from 'node:util';
import { proceduralDataset, summarize } from '../data/dataset.ts';
import { writeDataset } from '../data/writeDataset.ts';
import { canonicalRig, shoulderRestPosition } from '../rig/index.ts';
import { UsageError } from './errors.ts';

export const datasetUsage =
  'rlanimate dataset --source procedural --out data/NAME [--seed N] [--force]';

/** Builds the paper's protocol from the procedural generator and prints its summary. */
export function datasetCommand(argv: string[]): string {
  const { values } = parseArgs({
    args: argv,
    options: {
      source: { type: 'string' },
      out: { type: 'string' },
      seed: { type: 'string', default: '1' },
      force: { type: 'boolean', default: false },
    },
    strict: true,
  });
  if (!values.source || !values.out) throw new UsageError(`usage: ${datasetUsage}`);
  if (values.source !== 'procedural')
    throw new UsageError(
      `--source ${values.source}: only 'procedural' is available so far (importing Mixamo folders is not built yet)`,
    );
  const seed = Number(values.seed);
  if (!Number.isInteger(seed) || seed < 0)
    throw new UsageError(`--seed must be a non-negative integer, not '${values.seed}'`);
  const rig = canonicalRig;
  const data = proceduralDataset(rig, seed);
  const summary = summarize(rig, data, (arm) => shoulderRestPosition(rig, arm));
  try {
    writeDataset(
      values.out,
      data,
      { source: 'procedural', seed, rigSha256: rig.sha256 },
      summary,
      values.force,
    );
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  return JSON.stringify({ out: values.out, ...summary });
}
