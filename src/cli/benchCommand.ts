import { strictNumber } from './strictNumber.ts';
import { parseArgs } from 'node:util';
import { directoryReader } from '../agent/nodeReader.ts';
import { formatBrowserBench, runBrowserBench } from '../bench/browserBench.ts';
import { browserBenchMissing } from '../bench/browserPage.ts';
import { formatCompare, runCompare } from '../bench/compareBench.ts';
import { formatBench, runBench } from '../bench/runBench.ts';
import { canonicalRig } from '../rig/index.ts';
import { DEFAULT_MODELS_DIR } from './defaultModelsDir.ts';
import { UsageError } from './errors.ts';

export const benchUsage =
  'rlanimate bench [--models DIR] [--runs N] [--json]\n' +
  '  rlanimate bench --compare REF [--agents 1,8,64,256] [--models DIR] [--runs N] [--json]\n' +
  '  rlanimate bench --browser [--agents 1,8,64,256] [--repeats N] [--frames N] [--json]';

const positiveInteger = (name: string, text: string, least = 1) => {
  const n = strictNumber(text);
  if (!Number.isInteger(n) || n < least)
    throw new UsageError(`--${name} must be an integer of at least ${least}, not '${text}'`);
  return n;
};

const poolSizes = (text: string) =>
  text.split(',').map((n) => {
    const size = strictNumber(n);
    if (!Number.isInteger(size) || size < 1 || size > 1024)
      throw new UsageError(`--agents must list pool sizes from 1 to 1024, not '${text}'`);
    return size;
  });

export async function benchCommand(argv: string[]): Promise<string> {
  const { values } = parseArgs({
    args: argv,
    options: {
      models: { type: 'string' },
      runs: { type: 'string' },
      json: { type: 'boolean', default: false },
      browser: { type: 'boolean', default: false },
      agents: { type: 'string' },
      repeats: { type: 'string' },
      frames: { type: 'string' },
      compare: { type: 'string' },
    },
    strict: true,
  });
  if (values.browser) {
    if (values.compare !== undefined)
      throw new UsageError('--compare does not apply to bench --browser');
    return browserBench(values);
  }
  for (const name of ['repeats', 'frames'] as const)
    if (values[name] !== undefined)
      throw new UsageError(`--${name} applies to bench --browser only`);
  const runs = positiveInteger('runs', values.runs ?? '400', 10);
  if (values.compare !== undefined) return compareBench(values.compare, runs, values);
  if (values.agents !== undefined)
    throw new UsageError('--agents applies to bench --browser and bench --compare only');
  let result;
  try {
    result = await runBench(
      directoryReader(values.models ?? DEFAULT_MODELS_DIR),
      canonicalRig,
      runs,
    );
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  return values.json ? JSON.stringify(result) : formatBench(result);
}

async function browserBench(values: {
  models?: string;
  runs?: string;
  json: boolean;
  agents?: string;
  repeats?: string;
  frames?: string;
}): Promise<string> {
  for (const name of ['models', 'runs'] as const)
    if (values[name] !== undefined)
      throw new UsageError(
        `--${name} does not apply to bench --browser (it measures the demo build and its models; see --repeats and --frames)`,
      );
  const agents = values.agents === undefined ? undefined : poolSizes(values.agents);
  const repeats =
    values.repeats === undefined ? undefined : positiveInteger('repeats', values.repeats);
  const frames =
    values.frames === undefined ? undefined : positiveInteger('frames', values.frames, 10);
  const missing = browserBenchMissing();
  if (missing) throw new UsageError(missing);
  let result;
  try {
    result = await runBrowserBench({ agents, repeats, frames });
  } catch (e) {
    throw new UsageError(`bench --browser: ${(e as Error).message}`);
  }
  return values.json ? JSON.stringify(result) : formatBrowserBench(result);
}

/** This runtime's step against REF's, in one run (bench/compareBench.ts). */
async function compareBench(
  ref: string,
  runs: number,
  values: { models?: string; json: boolean; agents?: string },
): Promise<string> {
  if (ref.trim() === '')
    throw new UsageError('--compare takes a git ref or a folder, not an empty string');
  const agents = poolSizes(values.agents ?? '1,8,64,256');
  let result;
  try {
    result = await runCompare({
      ref,
      models: values.models ?? DEFAULT_MODELS_DIR,
      runs,
      agents,
    });
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  return values.json ? JSON.stringify(result) : formatCompare(result);
}
