/**
 * What a viewer sees of the hands that the score averages away (docs/contract.md, "Metrics"):
 * a hand in the head, a waving hand's clearance from the face, a hold that drifts, and how far a
 * wave's wrist travels side to side. Capsules as training's (training/rlanimate/body.py): the
 * head from the Head joint to HeadTop_End, HEAD_RADIUS_M; the hand from the wrist to the
 * fingertip, HAND_RADIUS_M.
 */
import { ELBOW, INDEX, SIDE, TIP_SIDE, WRIST } from './joints.ts';
import { HAND_RADIUS_M, segmentDistance } from './penetration.ts';
import { FRAME_SIZE, checkArm, type PositionSequence, type TipSequence } from './sequence.ts';

export const HEAD_RADIUS_M = 0.095;
/** The hold: the frames whose index base is within this fraction of its farthest reach. */
export const HOLD_BAND = 0.9;

/** The head's axis per frame: Head then HeadTop_End, [frames * 6] (root frame). */
export interface HeadSequence {
  frames: number;
  data: Float64Array;
}

type Point = [number, number, number];
const at = (data: ArrayLike<number>, o: number): Point => [data[o], data[o + 1], data[o + 2]];
const dist = (a: Point, b: Point) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

function checkFrames(x: PositionSequence, other: { frames: number }, name: string): void {
  if (other.frames !== x.frames)
    throw new Error(`${name} has ${other.frames} frames, the positions ${x.frames}`);
}

/**
 * The surface gap (metres, negative where they overlap) between the `arm`'s hand (wrist to
 * fingertip, HAND_RADIUS_M) and the head (HEAD_RADIUS_M) at frame t.
 */
export function handHeadGapM(
  x: PositionSequence,
  tips: TipSequence,
  head: HeadSequence,
  arm: 'left' | 'right',
  t: number,
): number {
  const wrist = at(x.data, t * FRAME_SIZE + (SIDE[arm] + WRIST) * 3);
  const tip = at(tips.data, t * 6 + TIP_SIDE[arm] * 3);
  const h0 = at(head.data, t * 6),
    h1 = at(head.data, t * 6 + 3);
  return segmentDistance(h0, h1, wrist, tip) - HEAD_RADIUS_M - HAND_RADIUS_M;
}

/** How deep (metres) either hand goes into the head at worst: max(0, -min gap). */
export function handHeadPenetrationM(
  x: PositionSequence,
  tips: TipSequence,
  head: HeadSequence,
): number {
  checkFrames(x, tips, 'tips');
  checkFrames(x, head, 'head');
  let worst = 0;
  for (let t = 0; t < x.frames; t++)
    for (const arm of ['left', 'right'] as const)
      worst = Math.max(worst, -handHeadGapM(x, tips, head, arm, t));
  return worst;
}

/**
 * A waving hand's clearance from the face (metres): the least gap between the `arm`'s hand and
 * the head over the gesture, its inward swings included (negative: in the head).
 */
export function faceClearanceM(
  x: PositionSequence,
  tips: TipSequence,
  head: HeadSequence,
  arm: 'left' | 'right',
): number {
  checkArm(arm);
  checkFrames(x, tips, 'tips');
  checkFrames(x, head, 'head');
  let least = Infinity;
  for (let t = 0; t < x.frames; t++) least = Math.min(least, handHeadGapM(x, tips, head, arm, t));
  return least;
}

/** The hold's frames [start, end): the longest run whose index base is HOLD_BAND of its farthest. */
export function holdFrames(x: PositionSequence, arm: 'left' | 'right'): [number, number] {
  checkArm(arm);
  const o = (SIDE[arm] + INDEX) * 3;
  const first = at(x.data, o);
  const reach = Array.from({ length: x.frames }, (_, t) =>
    dist(at(x.data, t * FRAME_SIZE + o), first),
  );
  const most = Math.max(...reach);
  let best: [number, number] = [0, 0];
  for (let t = 0, run = -1; t <= x.frames; t++) {
    const on = t < x.frames && most > 0 && reach[t] >= HOLD_BAND * most;
    if (on && run < 0) run = t;
    else if (!on && run >= 0) {
      if (t - run > best[1] - best[0]) best = [run, t];
      run = -1;
    }
  }
  return best;
}

/** How far (metres) the fingertip wanders over the hold: its farthest from where the hold begins. */
export function holdDriftM(x: PositionSequence, tips: TipSequence, arm: 'left' | 'right'): number {
  checkFrames(x, tips, 'tips');
  const [start, end] = holdFrames(x, arm);
  if (end <= start) return 0;
  const o = TIP_SIDE[arm] * 3;
  const first = at(tips.data, start * 6 + o);
  let most = 0;
  for (let t = start; t < end; t++) most = Math.max(most, dist(at(tips.data, t * 6 + o), first));
  return most;
}

/**
 * A wave's side-to-side travel (metres): the range of the wrist's x over the frames where the
 * forearm is raised (the wrist above the elbow).
 */
export function wristTravelM(x: PositionSequence, arm: 'left' | 'right'): number {
  checkArm(arm);
  const w = (SIDE[arm] + WRIST) * 3,
    e = (SIDE[arm] + ELBOW) * 3;
  let lo = Infinity,
    hi = -Infinity;
  for (let t = 0; t < x.frames; t++) {
    const o = t * FRAME_SIZE;
    if (x.data[o + w + 1] <= x.data[o + e + 1]) continue;
    lo = Math.min(lo, x.data[o + w]);
    hi = Math.max(hi, x.data[o + w]);
  }
  return hi >= lo ? hi - lo : 0;
}

/** Steps slower than this (metres a step) are the hand at rest: no spike is measured there. */
export const SPIKE_FLOOR_M = 0.005;

/**
 * The fingertip's largest speed spike: over the steps t outside the hold whose speed
 * |tip_t - tip_(t-1)| is at least SPIKE_FLOOR_M, the largest ratio of that speed to the mean of
 * its neighbours' (t-1 and t+1). A smooth reach or release stays near 1; a correction that
 * arrives or leaves within a step shows as a ratio of 2 or more.
 */
export function speedSpikeRatio(
  x: PositionSequence,
  tips: TipSequence,
  arm: 'left' | 'right',
): number {
  checkFrames(x, tips, 'tips');
  const [start, end] = holdFrames(x, arm);
  const o = TIP_SIDE[arm] * 3;
  const speed = (t: number) => dist(at(tips.data, t * 6 + o), at(tips.data, (t - 1) * 6 + o));
  let most = 1;
  for (let t = 2; t < x.frames - 1; t++) {
    if (t > start && t < end) continue;
    const v = speed(t);
    if (v < SPIKE_FLOOR_M) continue;
    const around = (speed(t - 1) + speed(t + 1)) / 2;
    most = Math.max(most, v / Math.max(around, SPIKE_FLOOR_M / 2));
  }
  return most;
}
