import { parseArgs } from 'node:util';
import { canonicalRig, defaultCodec, describeLocalPose, poseFromAction } from '../rig/index.ts';
import { UsageError } from './errors.ts';
import { readJsonFile } from './readJson.ts';

export const fkUsage =
  'rlanimate fk --pose POSE.json   (POSE: the 45-number action vector in [0, 1])';

/** Prints the 42-number description of a pose given as an action vector. */
export function fkCommand(argv: string[]): string {
  const { values } = parseArgs({ args: argv, options: { pose: { type: 'string' } }, strict: true });
  if (!values.pose) throw new UsageError(`usage: ${fkUsage}`);
  const codec = defaultCodec(canonicalRig);
  const action = readJsonFile(values.pose, 'pose');
  if (!Array.isArray(action) || action.length !== codec.size) {
    throw new UsageError(
      `pose: expected an array of ${codec.size} numbers, got ${Array.isArray(action) ? action.length : typeof action}`,
    );
  }
  const bad = action.findIndex((v) => typeof v !== 'number' || !Number.isFinite(v));
  if (bad >= 0) throw new UsageError(`pose: element ${bad} is NaN, Infinity or not a number`);
  const outside = action.findIndex((v) => v < 0 || v > 1);
  if (outside >= 0)
    throw new UsageError(`pose: element ${outside} is ${action[outside]}, outside [0, 1]`);
  const local = poseFromAction(canonicalRig, codec, action as number[]);
  return JSON.stringify(Array.from(describeLocalPose(canonicalRig, local)));
}
