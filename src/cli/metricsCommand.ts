import { parseArgs } from 'node:util';
import {
  MetricInputError,
  fingerErrorDeg,
  maxJointStep,
  meanJointErrorCm,
  score,
  scoreWithoutPenalty,
  smoothness,
  toSequence,
  toTipSequence,
  torsoPenetration,
  waveSwings,
  wristJerk,
} from '../metrics/index.ts';
import { canonicalRig } from '../rig/rig.ts';
import { UsageError } from './errors.ts';
import { parseVector3, readJsonFile } from './readJson.ts';

export const metricsUsage =
  "rlanimate metrics --gen GEN.json --ref REF.json [--arm left|right [--target x,y,z --tips GEN_TIPS.json]] (the finger error at a target needs gen's index fingertips, [frames][2][3])";

/**
 * Prints, for two [frames][10][3] sequences: score, smoothness, jerk, the score without its
 * penalty, the mean joint error, the largest joint step of gen and the deepest its arms go into
 * the torso (each with where); with --arm, both sequences' wave swings on that arm; with
 * --target and --tips (gen's index fingertips, [frames][2][3]), gen's pointing error on the
 * visible finger.
 */
export function metricsCommand(argv: string[]): string {
  const { values } = parseArgs({
    args: argv,
    options: {
      gen: { type: 'string' },
      ref: { type: 'string' },
      target: { type: 'string' },
      arm: { type: 'string' },
      tips: { type: 'string' },
    },
    strict: true,
  });
  if (!values.gen || !values.ref) throw new UsageError(`usage: ${metricsUsage}`);
  const arm = values.arm;
  if (arm !== undefined && arm !== 'left' && arm !== 'right')
    throw new UsageError(`--arm must be left or right, not '${arm}'`);
  if (values.target !== undefined && arm === undefined)
    throw new UsageError('--target needs --arm left|right');
  if (values.tips !== undefined && values.target === undefined)
    throw new UsageError('--tips needs --target and --arm');
  if (values.target !== undefined && values.tips === undefined)
    throw new UsageError(
      "--target needs --tips GEN_TIPS.json: the finger error is measured on gen's fingertips",
    );
  try {
    const gen = toSequence(readJsonFile(values.gen, 'gen'), 'gen');
    const ref = toSequence(readJsonFile(values.ref, 'ref'), 'ref');
    const target =
      values.target === undefined ? undefined : parseVector3(values.target, '--target');
    const tips =
      values.tips === undefined
        ? undefined
        : toTipSequence(readJsonFile(values.tips, 'tips'), 'tips');
    const step = maxJointStep(gen);
    const contact = torsoPenetration(gen);
    const result: Record<string, unknown> = {
      score: score(gen, ref),
      smoothness: smoothness(gen, ref),
      jerk: wristJerk(gen),
      scoreWithoutPenalty: scoreWithoutPenalty(gen, ref),
      meanJointErrorCm: meanJointErrorCm(gen, ref),
      maxJointStepM: step.stepM,
      maxJointStepAt: {
        frame: step.frame,
        joint: canonicalRig.joints[canonicalRig.descriptionJoints[step.joint]],
      },
      torsoPenetrationM: contact.depthM,
      torsoPenetrationAt: { frame: contact.frame, arm: contact.arm, limb: contact.limb },
    };
    if (arm !== undefined)
      result.waveSwings = { gen: waveSwings(gen, arm), ref: waveSwings(ref, arm) };
    if (target !== undefined && tips !== undefined && arm !== undefined)
      result.fingerErrorDeg = fingerErrorDeg(gen, tips, target, arm);
    return JSON.stringify(result);
  } catch (e) {
    if (e instanceof MetricInputError) throw new UsageError(e.message);
    throw e;
  }
}
