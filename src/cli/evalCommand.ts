/**
 * `rlanimate eval`: where an agent stands on clips (docs/contract.md section 7). Bad input (a
 * missing or malformed clip or dataset, an unknown split, a model folder it cannot use) is a
 * UsageError: one line naming it, exit code 2.
 */
import { parseArgs } from 'node:util';
import { directoryReader } from '../agent/nodeReader.ts';
import { loadModels, type AgentModels } from '../agent/sessions.ts';
import { modelPortrayer } from '../eval/agentPortrayer.ts';
import { evaluate } from '../eval/evaluation.ts';
import { summarize } from '../eval/summary.ts';
import { canonicalRig } from '../rig/index.ts';
import { commandLine } from './commandLine.ts';
import { UsageError } from './errors.ts';
import { readEvalClips, SPLITS, type Split } from './evalClips.ts';
import { evalTables } from './evalTables.ts';
import type { CommandResult } from './result.ts';

export const evalUsage =
  'rlanimate eval --models DIR --clips DATASET|DIR|FILE... [--split test|seen|train|all] [--baselines] [--json]';

export async function evalCommand(argv: string[]): Promise<CommandResult> {
  const { values, positionals } = parseArgs({
    args: argv,
    options: {
      models: { type: 'string' },
      clips: { type: 'string', multiple: true },
      split: { type: 'string', default: 'test' },
      baselines: { type: 'boolean', default: false },
      json: { type: 'boolean', default: false },
    },
    allowPositionals: true,
    strict: true,
  });
  const paths = [...(values.clips ?? []), ...positionals];
  if (!values.models || paths.length === 0) throw new UsageError(`usage: ${evalUsage}`);
  const split = values.split as Split;
  if (!SPLITS.includes(split))
    throw new UsageError(`--split must be test, seen, train or all, not '${values.split}'`);
  const rig = canonicalRig;
  const { clips, training, notes } = readEvalClips(rig, paths, split);
  if (clips.length === 0) throw new UsageError(`--clips: no clips in the ${split} split`);
  if (values.baselines && training.length === 0)
    throw new UsageError(
      '--baselines needs the training clips: give --clips a dataset folder (one with index.json)',
    );
  let models: AgentModels;
  try {
    models = await loadModels(directoryReader(values.models), rig);
  } catch (e) {
    throw new UsageError(`--models ${values.models}: ${(e as Error).message}`);
  }
  const result = await evaluate({
    rig,
    clips,
    training,
    agent: modelPortrayer(models, rig),
    baselines: values.baselines,
  });
  const means = summarize(result.perClip, result.portrayals);
  const output = values.json
    ? JSON.stringify({
        split,
        command: commandLine('eval', argv),
        models: values.models,
        clips: paths,
        portrayals: result.portrayals,
        means,
        perClip: result.perClip,
      })
    : evalTables(means, result.perClip, result.portrayals);
  return { output, code: 0, notes };
}
