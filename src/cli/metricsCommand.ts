import { parseArgs } from 'node:util';
import {
  MetricInputError,
  pointingErrorDeg,
  score,
  smoothness,
  toSequence,
  wristJerk,
} from '../metrics/index.ts';
import { UsageError } from './errors.ts';
import { parseVector3, readJsonFile } from './readJson.ts';

export const metricsUsage =
  'rlanimate metrics --gen GEN.json --ref REF.json [--target x,y,z --arm left|right]';

/** Prints {score, smoothness, jerk[, pointingErrorDeg]} for two [frames][10][3] sequences. */
export function metricsCommand(argv: string[]): string {
  const { values } = parseArgs({
    args: argv,
    options: {
      gen: { type: 'string' },
      ref: { type: 'string' },
      target: { type: 'string' },
      arm: { type: 'string' },
    },
    strict: true,
  });
  if (!values.gen || !values.ref) throw new UsageError(`usage: ${metricsUsage}`);
  if ((values.target === undefined) !== (values.arm === undefined)) {
    throw new UsageError('--target and --arm go together');
  }
  try {
    const gen = toSequence(readJsonFile(values.gen, 'gen'), 'gen');
    const ref = toSequence(readJsonFile(values.ref, 'ref'), 'ref');
    const result: Record<string, number> = {
      score: score(gen, ref),
      smoothness: smoothness(gen, ref),
      jerk: wristJerk(gen),
    };
    if (values.target !== undefined) {
      const arm = values.arm;
      if (arm !== 'left' && arm !== 'right')
        throw new UsageError(`--arm must be left or right, not '${arm}'`);
      result.pointingErrorDeg = pointingErrorDeg(gen, parseVector3(values.target, '--target'), arm);
    }
    return JSON.stringify(result);
  } catch (e) {
    if (e instanceof MetricInputError) throw new UsageError(e.message);
    throw e;
  }
}
