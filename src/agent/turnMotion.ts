/**
 * One turn of the character, step by step: its heading, and the pose laid over the stance (or
 * over the models' pose) while it turns. The feet step as in a real standing turn (the class of
 * public/models/turns.json nearest the angle, time-warped to the angle and eased to rest at both
 * ends); the torso and head twist toward the target first, for TURN_LEAD_S before the hips move,
 * and untwist as the hips come round; the models may start the point over the last
 * TURN_OVERLAP_S, so the arm rises as the turn ends. A turn that starts while the character is
 * still turning carries the rate it finds and lets it die away over TURN_SETTLE_S, so a new
 * click never jumps the rate; a turn of 0 is only that settling.
 */
import shippedTurns from '../../public/models/turns.json';
import { applyFraction } from '../rig/pose.ts';
import { mul } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import { holdStep } from './hold.ts';
import { nearestTurn, parseTurns, type TurnCurves, type TurnSet } from './turnClips.ts';

/** Seconds the upper body twists toward the target before the hips and feet move. */
export const TURN_LEAD_S = 0.3;
/** The most the torso and head twist ahead of the hips, degrees. */
export const TURN_MAX_LEAD_DEG = 50;
/** The last seconds of a turn over which the point's own motion begins. */
export const TURN_OVERLAP_S = 0.4;
/** Seconds over which the rate of a turn that is interrupted dies away. */
export const TURN_SETTLE_S = 0.3;
/** The lead where the character is already turning (a click during a turn), seconds. */
const TURNING_LEAD_S = 0.1;
/** The share of the clip's time at each end over which it is eased to rest and back. */
const EASE = 0.2;
/** How much longer than its clip a turn of the clip's angle takes: the ease to rest at both ends. */
const EASED_LENGTH = 1 / (1 - EASE);
/** Frames over which the legs are handed to the turn and back (three/gestureLayer.ts shows them by this weight). */
const LEG_HANDOVER = 6;
/** Each joint's share of the lead's twist, spine to head. */
const TWIST_SHARES: [string, number][] = [
  ['Spine', 0.15],
  ['Spine1', 0.15],
  ['Spine2', 0.2],
  ['Neck', 0.2],
  ['Head', 0.3],
];

interface RigTurns {
  set: TurnSet;
  twist: Int32Array;
  shares: Float64Array;
  /** The leg joints of the set (the spine's are the models' joints too). */
  legs: Int32Array;
}

const perRig = new WeakMap<Rig, RigTurns>();

/** The shipped turns on `rig` (parsed once per rig). */
export function rigTurns(rig: Rig): RigTurns {
  let t = perRig.get(rig);
  if (!t) {
    const set = parseTurns(rig, shippedTurns, 'public/models/turns.json');
    t = {
      set,
      twist: Int32Array.from(TWIST_SHARES, ([n]) => rig.index(n)),
      shares: Float64Array.from(TWIST_SHARES, ([, s]) => s),
      legs: set.joints.filter((j) => /Leg|Foot|Toe/.test(rig.joints[j])),
    };
    perRig.set(rig, t);
  }
  return t;
}

/**
 * Time s in [0, 1] to the clip's time: its rate rises from 0 as a smoothstep over the first EASE
 * of the time, holds, and falls over the last (the integral of that rate, normalised).
 */
function eased(s: number): number {
  const ramp = (x: number) => EASE * (x * x * x - (x * x * x * x) / 2);
  if (s > 1 - EASE) return 1 - eased(1 - s);
  const u = s < EASE ? ramp(s / EASE) : EASE / 2 + (s - EASE);
  return u / (1 - EASE);
}

const smoothstep = (x: number) => (x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x));
const _q = new Float64Array(4);

export class TurnMotion {
  /** Steps the turn takes. */
  readonly frames: number;
  /** The steps up to and including this one turn alone; the models step the gesture after it. */
  readonly overlapFrom: number;
  private readonly turns: RigTurns;
  private readonly curves: TurnCurves | null;
  private readonly lead: number;
  private readonly clipFrames: number;
  private readonly amplitude: number;
  private readonly settle: number;

  /**
   * From heading `from` to `to` (radians), the character turning at `rate` radians a step when
   * it starts (`turning`: it is in a turn, perhaps still leading with the torso); the overlap ends before the gesture of `gestureFrames` steps reaches its hold.
   */
  constructor(
    rig: Rig,
    readonly from: number,
    readonly to: number,
    private readonly rate: number,
    turning: boolean,
    gestureFrames: number,
  ) {
    this.turns = rigTurns(rig);
    const angle = to - from;
    this.settle = rate === 0 ? 0 : Math.round(TURN_SETTLE_S * rig.fps);
    if (angle === 0) {
      this.curves = null;
      this.lead = this.clipFrames = this.amplitude = 0;
      this.frames = this.settle;
      this.overlapFrom = 0;
      return;
    }
    const c = (this.curves = nearestTurn(this.turns.set, angle));
    const ratio = Math.abs(angle / c.angle);
    this.amplitude = Math.min(1, ratio);
    this.lead = Math.max(1, Math.round((turning ? TURNING_LEAD_S : TURN_LEAD_S) * rig.fps));
    this.clipFrames = Math.max(
      LEG_HANDOVER * 2,
      Math.round(c.seconds * EASED_LENGTH * Math.sqrt(ratio) * rig.fps),
    );
    this.frames = Math.max(this.settle, this.lead + this.clipFrames);
    const overlap = Math.max(
      0,
      Math.min(Math.round(TURN_OVERLAP_S * rig.fps), holdStep(gestureFrames) - 1),
    );
    this.overlapFrom = Math.max(0, this.frames - overlap);
  }

  /** The heading after `k` steps. */
  heading(k: number): number {
    return this.planned(k) + this.carried(k);
  }

  /** How much of the legs' pose is the turn's after `k` steps, 0 to 1 (0 where the feet stay). */
  legWeight(k: number): number {
    if (!this.curves) return 0;
    const end = this.lead + this.clipFrames;
    return (
      smoothstep((k - this.lead + LEG_HANDOVER) / LEG_HANDOVER) *
      smoothstep((end - k) / LEG_HANDOVER)
    );
  }

  /**
   * Lays the turn after `k` steps over `pose` (folded local rotations): the clip's offsets on the
   * spine and legs, and the upper body's lead about the vertical. Allocates nothing.
   */
  layer(pose: Float64Array, k: number): void {
    const c = this.curves;
    if (!c) return;
    const u = this.clipTime(k);
    const { set, twist, shares } = this.turns;
    for (let i = 0; i < set.joints.length; i++) {
      c.offsetAt(u, i, _q, 0);
      const o = set.joints[i] * 4;
      applyFraction(pose, o, pose, o, _q, 0, this.amplitude);
    }
    const remaining = this.to - this.planned(k);
    const max = (TURN_MAX_LEAD_DEG * Math.PI) / 180;
    const lead =
      Math.sign(remaining) * Math.min(Math.abs(remaining), max) * smoothstep(k / this.lead);
    for (let i = 0; i < twist.length; i++) {
      const a = lead * shares[i];
      _q[0] = Math.cos(a / 2);
      _q[1] = _q[3] = 0;
      _q[2] = Math.sin(a / 2);
      const o = twist[i] * 4;
      // About the parent's vertical: before the joint's own rotation.
      mul(pose, o, _q, 0, pose, o);
    }
  }

  /** The clip's normalised time after `k` steps: held at 0 through the lead, eased at both ends. */
  private clipTime(k: number): number {
    return eased(Math.min(1, Math.max(0, (k - this.lead) / this.clipFrames)));
  }

  private planned(k: number): number {
    if (!this.curves) return this.from;
    return this.from + (this.to - this.from) * this.curves.yawAt(this.clipTime(k));
  }

  /** The rate found at the start, dying away: rate * k * (1 - k/T)^2, 0 from T on. */
  private carried(k: number): number {
    if (k >= this.settle) return 0;
    const f = 1 - k / this.settle;
    return this.rate * k * f * f;
  }
}
