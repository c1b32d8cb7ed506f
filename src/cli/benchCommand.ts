import { parseArgs } from 'node:util';
import { directoryReader } from '../agent/nodeReader.ts';
import { formatBench, runBench } from '../bench/runBench.ts';
import { canonicalRig } from '../rig/index.ts';
import { DEFAULT_MODELS_DIR } from './defaultModelsDir.ts';
import { UsageError } from './errors.ts';

export const benchUsage = 'rlanimate bench [--models DIR] [--runs N] [--json]';

export async function benchCommand(argv: string[]): Promise<string> {
  const { values } = parseArgs({
    args: argv,
    options: {
      models: { type: 'string', default: DEFAULT_MODELS_DIR },
      runs: { type: 'string', default: '400' },
      json: { type: 'boolean', default: false },
    },
    strict: true,
  });
  const runs = Number(values.runs);
  if (!Number.isInteger(runs) || runs < 10)
    throw new UsageError(`--runs must be an integer of at least 10, not '${values.runs}'`);
  let result;
  try {
    result = await runBench(directoryReader(values.models), canonicalRig, runs);
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  return values.json ? JSON.stringify(result) : formatBench(result);
}
