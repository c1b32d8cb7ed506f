/**
 * Flags on an imported clip: reasons it should not train a model of one gesture as it stands.
 * A flagged clip still imports (with its reason in the import report); datasets leave it out
 * unless asked to keep it. Thresholds were calibrated on ../shared/mixamo (positions after
 * trimming rest, lengths over the arm's length, shoulder to elbow to wrist at the first frame):
 * - type-mismatch: the folder (or --type) says one gesture and the motion looks like the other;
 * - mid-gesture: a wave whose hand is already raised at its first frame: no raise phase, a cut
 *   from the middle of a wave (a loop whose first and last frames are one pose, or a fraction
 *   of a second of swinging). The wrist's height above the shoulder at the first frame is -0.92
 *   to -0.98 arm lengths for every wave that starts at rest, and -0.13 to +0.20 for the ten
 *   that start mid-gesture (wave-dd2e0d62, waving-17d400d8, -256a66b0, -393c693c, -47e07ed0,
 *   -6d7fd8a8, -9e6543f7, -bye-c432c69f, -dcfb956e, -e6ddaaf9); MID_GESTURE_HEIGHT lies between;
 * - several-gestures: a hand that leaves its starting pose (beyond half its farthest reach, for
 *   a hand that reaches at least GESTURE_MIN_REACH), comes back within GESTURE_RETURN of it and
 *   leaves again. Two files do: angry-point-aede3a62 (two jabs, the hand back within 0.01 arm
 *   lengths in between) and waving-393c693c (a 9.5 s loop of four waves, back within 0.05); in
 *   every other file each reaching hand passes half its farthest reach once;
 * - too-long: more than MAX_ACTIVE_S of motion after trimming rest. Three files run longer:
 *   pointing-0a6425ae (5.2 s), waving-bye-7b61e34e (7.3 s) and waving-393c693c (9.4 s); the
 *   next longest last 4.7 s.
 * - no-swing: a wave whose raised forearm swings side to side fewer than twice (fewer than
 *   WAVE_MIN_REVERSALS turns of 8 degrees or more, the metrics' waveSwings), which a viewer does
 *   not see as waving. On ../shared/mixamo the Waving clips turn 4 to 8 times; the Hand Raising
 *   clips (31 degrees) and the Standing Greetings (19 degrees) turn 3 times, Wave (6cb152b7) 3,
 *   the half-second Waving Gestures 1 or 2;
 * - not-a-gesture: neither hand travels GESTURE_MIN_REACH arm lengths from where it starts (an
 *   idle, a nod, a shrug): whatever the folder or --type says, there is no point or wave to
 *   learn. Every point and wave of ../shared/mixamo reaches farther; its idles move their wrists
 *   a few centimetres;
 * - finger-curled: a point whose index finger is not extended at the hold, so its finger shows
 *   no direction to label: the finger (index base to tip) bends more than MAX_FINGER_BEND_DEG
 *   from the hand's line (wrist to index base). Extended fingers bend 10 to 46 degrees (the angry
 *   points most); pointing-7e219a4c, -c7af743e and -ec38d1f2 close the hand in a fist (137 to
 *   145 degrees).
 */
import { waveSwings, type PositionSequence, type TipSequence } from '../metrics/index.ts';
import type { Arm, GestureType } from '../rig/objective.ts';
import { INDEX, SHOULDER, SIDE, WRIST, armLength, at, dist } from './jointPositions.ts';
import type { MotionLabel } from './label.ts';

export type FlagCode =
  | 'not-a-gesture'
  | 'type-mismatch'
  | 'mid-gesture'
  | 'several-gestures'
  | 'too-long'
  | 'no-swing'
  | 'finger-curled';

export interface ClipFlag {
  code: FlagCode;
  /** One sentence for the import report. */
  reason: string;
}

/** Arm lengths of the wrist above the shoulder at the first frame that make a wave start raised. */
export const MID_GESTURE_HEIGHT = -0.5;
/** Arm lengths a hand must travel from its starting pose to count as gesturing. */
export const GESTURE_MIN_REACH = 0.5;
/** Arm lengths from its starting pose within which a hand is back at rest between gestures. */
export const GESTURE_RETURN = 0.2;
export const MAX_ACTIVE_S = 5;
export const MAX_FINGER_BEND_DEG = 90;
/** Reversals of the raised forearm that make a wave: twice side to side and back. */
export const WAVE_MIN_REVERSALS = 4;

/** The wrist's height above its shoulder at the first frame, in arm lengths. */
export function startHeight(x: PositionSequence, arm: Arm): number {
  const s = SIDE[arm];
  return (at(x, 0, s + WRIST)[1] - at(x, 0, s + SHOULDER)[1]) / armLength(x, arm);
}

/** The wrist's distance from where it starts, per frame, in arm lengths. */
function wristReach(x: PositionSequence, arm: Arm): number[] {
  const s = SIDE[arm];
  const length = armLength(x, arm);
  const start = at(x, 0, s + WRIST);
  return Array.from({ length: x.frames }, (_, t) => dist(at(x, t, s + WRIST), start) / length);
}

/** The farthest the wrist travels from where it starts, in arm lengths. */
export function farthestReach(x: PositionSequence, arm: Arm): number {
  return Math.max(...wristReach(x, arm));
}

/**
 * How many times the hand leaves its starting pose: beyond half its farthest reach, after being
 * back within GESTURE_RETURN arm lengths of it (0 for a hand that never reaches
 * GESTURE_MIN_REACH).
 */
export function gestureCount(x: PositionSequence, arm: Arm): number {
  const reach = wristReach(x, arm);
  const farthest = Math.max(...reach);
  if (farthest < GESTURE_MIN_REACH) return 0;
  let count = 0,
    out = false;
  for (const r of reach) {
    if (!out && r > farthest / 2) [out, count] = [true, count + 1];
    else if (out && r < GESTURE_RETURN) out = false;
  }
  return count;
}

/** How far the index finger (base to tip) bends from the hand's line (wrist to base), degrees. */
export function fingerBendDeg(x: PositionSequence, tips: TipSequence, t: number, arm: Arm): number {
  const s = SIDE[arm];
  const w = at(x, t, s + WRIST),
    b = at(x, t, s + INDEX);
  const o = (t * 2 + (arm === 'left' ? 0 : 1)) * 3;
  const hand = [b[0] - w[0], b[1] - w[1], b[2] - w[2]];
  const finger = [tips.data[o] - b[0], tips.data[o + 1] - b[1], tips.data[o + 2] - b[2]];
  const cos =
    (hand[0] * finger[0] + hand[1] * finger[1] + hand[2] * finger[2]) /
    (Math.hypot(...hand) * Math.hypot(...finger) || 1);
  return (Math.acos(Math.min(1, Math.max(-1, cos))) * 180) / Math.PI;
}

/** The flags of a trimmed clip's motion labelled `type` (from `typeSource`). */
export function motionFlags(
  x: PositionSequence,
  tips: TipSequence,
  fps: number,
  type: GestureType,
  typeSource: string,
  motion: MotionLabel,
): ClipFlag[] {
  const flags: ClipFlag[] = [];
  const reach = Math.max(farthestReach(x, 'left'), farthestReach(x, 'right'));
  if (reach < GESTURE_MIN_REACH) {
    flags.push({
      code: 'not-a-gesture',
      reason: `no hand leaves its starting pose (the farthest travels ${reach.toFixed(2)} arm lengths; a gesture's hand travels at least ${GESTURE_MIN_REACH}): an idle or a pose, not a ${type}`,
    });
    return flags;
  }
  if (type !== motion.motionType)
    flags.push({
      code: 'type-mismatch',
      reason: `labelled ${type} (${typeSource}) but the motion looks like ${motion.motionType === 'wave' ? 'waving' : 'pointing'} (${motion.oscillation.reversals} reversals)`,
    });
  const height = startHeight(x, motion.arm);
  if (type === 'wave' && height > MID_GESTURE_HEIGHT)
    flags.push({
      code: 'mid-gesture',
      reason: `starts mid-gesture: the ${motion.arm} hand is already raised at the first frame (${height.toFixed(2)} arm lengths above the shoulder; a wave from rest starts below ${MID_GESTURE_HEIGHT})`,
    });
  const counts = (['left', 'right'] as const).map((arm) => [arm, gestureCount(x, arm)] as const);
  const [arm, n] = counts[0][1] >= counts[1][1] ? counts[0] : counts[1];
  if (n > 1)
    flags.push({
      code: 'several-gestures',
      reason: `${n} gestures: the ${arm} hand leaves its starting pose, comes back to it and leaves again`,
    });
  if (type === 'wave') {
    const swings = waveSwings(x, motion.arm);
    if (swings.reversals < WAVE_MIN_REVERSALS)
      flags.push({
        code: 'no-swing',
        reason: `the raised ${motion.arm} forearm swings side to side ${swings.reversals} times (at least ${WAVE_MIN_REVERSALS} make a wave)`,
      });
  }
  if (type === 'point') {
    const bend = fingerBendDeg(x, tips, motion.apexFrame, motion.arm);
    if (bend > MAX_FINGER_BEND_DEG)
      flags.push({
        code: 'finger-curled',
        reason: `the ${motion.arm} index finger is curled at the hold (${bend.toFixed(0)} degrees from the hand's line, more than ${MAX_FINGER_BEND_DEG}): no finger direction to label`,
      });
  }
  const seconds = (x.frames - 1) / fps;
  if (seconds > MAX_ACTIVE_S)
    flags.push({
      code: 'too-long',
      reason: `${seconds.toFixed(1)} s of motion after trimming rest (more than ${MAX_ACTIVE_S} s)`,
    });
  return flags;
}
