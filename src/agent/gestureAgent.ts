/**
 * One agent of a pool: its current gesture and queue, its condition, its poses and its events.
 * A gesture starts from the agent's current pose (or from a pose the caller gives), with the
 * models' recurrent state reset; the pool steps it (agent/pool.ts).
 */
import { ACTION_SIZE, type ActionCodec } from '../rig/codec.ts';
import { gestureCues } from '../rig/cues.ts';
import { DESCRIPTION_SIZE, describeLocalPose } from '../rig/description.ts';
import {
  gestureHead,
  pointDirection,
  shoulderRestPosition,
  type Arm,
  type Gesture,
} from '../rig/objective.ts';
import { applyFraction, blendPoses } from '../rig/pose.ts';
import { inv, mul } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import type { ConditionLayout } from './condition.ts';
import { holdStep, holdSteps, type Hold } from './hold.ts';
import { HoldPose } from './holdPose.ts';
import { TargetReader, checkTarget, isMovingTarget, type PointTarget } from './pointTarget.ts';
import { shown } from './shown.ts';
import { checkStartPose, startAction } from './startPose.ts';
import type { StyleTable } from './styles.ts';
import { TurnMotion, rigTurns } from './turnMotion.ts';
import { toHeadingFrame, turnFor } from './turning.ts';

/** Steps over which a gesture that interrupts another relaxes from the pose it finds, while it turns. */
const RELAX_FRAMES = 15;
/** Steps over which the models' first poses are blended in from the pose shown before them, after a turn or an interruption. */
const START_FRAMES = 8;
const _q = new Float64Array(4);
const smoothstep = (x: number) => (x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x));

interface GestureOptions {
  frames?: number;
  /** A style name: agent.json's styles or one added with pool.addStyle; the type's default when omitted. */
  style?: string;
  /**
   * The local pose [J * 4] to start from (the frame of an idle clip, say); the agent's current
   * pose when omitted. Its joints outside the action are kept from then on.
   */
  startPose?: ArrayLike<number>;
}

export interface PointOptions extends GestureOptions {
  /**
   * The embedder's root frame (the character's at heading 0), metres: three numbers, or a
   * moving target read at every step while the point reaches and holds (a function returning
   * them, or an object with getWorldPosition such as a three.js Object3D: agent/pointTarget.ts).
   */
  target: PointTarget;
  /**
   * Seconds to hold the point at its hold phase (0 to MAX_HOLD_S), or 'until-release' to hold
   * until agent.release(); none when omitted.
   */
  hold?: Hold;
  /** Defaults to the side the target is on (the character's left is +X). */
  arm?: Arm;
  /**
   * Whether a target more than TURN_THRESHOLD_DEG from ahead is turned to first (agent/turning.ts);
   * false (the default) points from where the character faces and refuses a target behind it.
   */
  turn?: boolean;
}

export interface WaveOptions extends GestureOptions {
  arm: Arm;
  exaggeration: number;
}

/**
 * A point at `target` (root frame, metres) with `arm`, by default the side the target is on
 * (the character's left is +X); a target behind the character is refused.
 */
export function pointGesture(rig: Rig, target: ArrayLike<number>, arm?: Arm): Gesture {
  const t = checkTarget(target);
  const side = arm ?? (t[0] >= 0 ? 'left' : 'right');
  if (pointDirection(rig, t, side)[2] < -0.35)
    throw new Error(
      'point: the target is behind the character; turn the character to face it first ' +
        '(point with turn: true turns it)',
    );
  return { type: 'point', target: Array.from(t), arm: side };
}

function checkOptions(call: 'point' | 'wave', options: unknown, example: string): void {
  if (typeof options !== 'object' || options === null || Array.isArray(options))
    throw new Error(`${call}: options must be an object such as ${example}, not ${shown(options)}`);
}

export interface GestureEnd {
  gesture: Gesture;
  /** The gesture's own steps taken (its hold's included), the turn before a point apart. */
  frames: number;
  /** The steps a point held for (0 where it did not hold). */
  heldFrames: number;
  /** The steps spent turning before a point (0 where it did not turn). */
  turnFrames: number;
  interrupted: boolean;
  /** Why a moving target stopped being followed (its function threw, say); null where it did not. */
  error: Error | null;
}

/** What an agent needs of its pool (an interface, so that this module does not import the pool). */
export interface AgentHost {
  readonly rig: Rig;
  readonly codec: ActionCodec;
  readonly styleTable: StyleTable;
  readonly conditionLayout: ConditionLayout;
  readonly defaultFrames: { point: number; wave: number };
  /** The joints a step may change; the rest hold the stance. */
  readonly movingJoints: Int32Array;
  /** Whether the pool turns pointing arms the last degrees onto their targets (a held point too). */
  readonly aimCorrection: boolean;
}

interface Pending {
  gesture: Gesture;
  head: Float64Array;
  frames: number;
  style: Float32Array;
  cues: Float64Array;
  startPose: Float64Array | null;
  /** The heading a point is made from (turned to first where the agent faces elsewhere); null for a wave. */
  heading: number | null;
  /** Steps to hold at the hold phase (Infinity until release; 0 for none). */
  hold: number;
  /** A moving target, read at every step until the hold ends; null for a fixed one. */
  follow: TargetReader | null;
}

export interface ActiveGesture extends Pending {
  /** Steps of progress taken, 0..frames; held at `holdAt` while the point holds. */
  t: number;
  /** The step a point holds at, and the steps it has held. */
  holdAt: number;
  held: number;
  /** Why the moving target stopped being followed, or null. */
  error: Error | null;
  /**
   * Steps of the turn before the gesture (0 where none; its last steps overlap the gesture's
   * first), and those taken.
   */
  turnFrames: number;
  turned: number;
}

export class GestureAgent {
  /** Local rotations [J * 4] of the canonical rig after the latest step, display layers applied. */
  readonly pose: Float64Array;
  /** What a binding shows: between the last two stepped poses, by the time into the next step (pool.update). */
  readonly displayPose: Float64Array;
  /** The real description d' [DESCRIPTION_SIZE] of `pose`. */
  readonly description: Float64Array = new Float64Array(DESCRIPTION_SIZE);
  /** The pose the joints outside the action are taken from: restPose, or the last start pose given. */
  readonly stance: Float64Array;
  /** The current gesture's condition row c [C]. */
  readonly condition: Float32Array;
  active: ActiveGesture | null = null;
  /**
   * The yaw (radians about +Y) of the character's root from the embedder's root frame after the
   * latest step, for the embedder (or MixamoBinding) to turn the character by. Continuous: a
   * turn goes the short way round and the value is not wrapped.
   */
  heading = 0;
  /** What a binding shows: `heading` between the last two steps, as displayPose. */
  displayHeading = 0;
  /**
   * How much of the legs' pose is the turn's (0 to 1), for a layer over an idle to show the
   * steps by (three/gestureLayer.ts); 0 where the character is not turning.
   */
  legWeight = 0;
  private previousHeading = 0;
  private turn: TurnMotion | null = null;
  /** The joints a turn or a blend may change: the moving joints and the legs. */
  private readonly turnJoints: Int32Array;
  /**
   * A blend from a pose shown before: that pose until its first step, then each joint's offset
   * from the pose that step reached, laid over the poses after it and dying away; its length in
   * steps and the steps it has left.
   */
  private readonly fadeFrom: Float64Array;
  private fadeFresh = false;
  private fadeFrames = 0;
  private fadeLeft = 0;
  /** The models' first step is to be blended in (after a turn, or where the gesture interrupted one). */
  private blendStart = false;
  private readonly previousPose: Float64Array;
  private readonly start = new Float32Array(ACTION_SIZE);
  /** The active gesture has not been stepped yet: its start and condition are still to be taken. */
  private fresh = false;
  private queue: Pending[] = [];
  /** The active point's shoulder at rest, where it follows a moving target; and that target now. */
  private shoulder: Float64Array | null = null;
  private readonly followed = new Float64Array(3);
  private readonly direction = new Float64Array(3);
  /** What a hold shows (made at the agent's first hold). */
  private holdPose: HoldPose | null = null;
  private listeners: ((e: GestureEnd) => void)[] = [];

  constructor(
    private readonly host: AgentHost,
    readonly index: number,
    restPose: Float64Array,
  ) {
    this.stance = Float64Array.from(restPose);
    this.pose = Float64Array.from(restPose);
    this.previousPose = Float64Array.from(restPose);
    this.displayPose = Float64Array.from(restPose);
    this.condition = new Float32Array(host.conditionLayout.size);
    describeLocalPose(host.rig, this.pose, this.description);
    const joints = new Set([...host.movingJoints, ...rigTurns(host.rig).legs]);
    this.turnJoints = Int32Array.from([...joints].sort((a, b) => a - b));
    this.fadeFrom = Float64Array.from(restPose);
  }

  /**
   * Points at a target (the embedder's root frame, metres), turning to it first where
   * `options.turn` is set and it is far round. Interrupts the current gesture unless queued.
   * The gesture's target is in the root frame of the heading it is made from.
   */
  point(options: PointOptions, queue = false): Gesture {
    checkOptions('point', options, '{ target: [x, y, z] }');
    const hold = holdSteps(options.hold, this.host.rig.fps);
    const follow = isMovingTarget(options.target)
      ? new TargetReader(options.target, this.host.rig.rootHeight)
      : null;
    const t = follow ? follow.read() : checkTarget(options.target);
    // A queued point starts where the gestures before it leave the character facing.
    const from = queue && this.active ? this.plannedHeading() : this.heading;
    const here = toHeadingFrame(t, from);
    const turn = options.turn === true ? turnFor(here) : 0;
    const heading = from + turn;
    const arm = options.arm ?? (turn > 0 ? 'left' : turn < 0 ? 'right' : undefined);
    const target = turn === 0 ? here : toHeadingFrame(t, heading);
    return this.begin(
      pointGesture(this.host.rig, target, arm),
      options.frames ?? this.host.defaultFrames.point,
      options,
      queue,
      heading,
      hold,
      follow,
    );
  }

  /** Waves with one arm, exaggeration in [0, 1]. Interrupts the current gesture unless queued. */
  wave(options: WaveOptions, queue = false): Gesture {
    checkOptions('wave', options, "{ arm: 'right', exaggeration: 0.5 }");
    return this.begin(
      { type: 'wave', arm: options.arm, exaggeration: options.exaggeration },
      options.frames ?? this.host.defaultFrames.wave,
      options,
      queue,
      null,
      0,
      null,
    );
  }

  /**
   * Ends the current point's hold (one until release, or a timed one early): it runs on from its
   * hold phase to its end. A point not yet at its hold does not hold. Nothing else changes.
   */
  release(): void {
    const a = this.active;
    if (a && a.hold > a.held) a.hold = a.held;
  }

  /** Called with each gesture that ends or is interrupted. Returns a function that unsubscribes. */
  onEnd(listener: (e: GestureEnd) => void): () => void {
    this.listeners.push(listener);
    return () => (this.listeners = this.listeners.filter((l) => l !== listener));
  }

  /** Stops the current gesture and clears the queue; the pose stays where it is. */
  stop(): void {
    if (this.active) this.emit(this.active, true);
    this.active = null;
    this.turn = null;
    this.legWeight = 0;
    this.fadeLeft = 0;
    this.queue = [];
  }

  get busy(): boolean {
    return this.active !== null;
  }

  /** Whether the character is turning (the active point's turn, or a turn's rate dying away). */
  get turning(): boolean {
    return this.turn !== null;
  }

  get rig(): Rig {
    return this.host.rig;
  }

  /** The joints a step moves (the action's, the eyes, the hand shape's fingers); the rest hold the stance. */
  get movingJoints(): Int32Array {
    return this.host.movingJoints;
  }

  private begin(
    gesture: Gesture,
    frames: number,
    options: GestureOptions,
    queue: boolean,
    heading: number | null,
    hold: number,
    follow: TargetReader | null,
  ): Gesture {
    if (!Number.isInteger(frames) || frames < 2 || frames > 3000)
      throw new Error(`frames must be an integer from 2 to 3000, not ${frames}`);
    const host = this.host;
    // Everything is checked here, so that a bad gesture throws from the call, not from a step.
    const pending: Pending = {
      gesture,
      head: gestureHead(host.rig, gesture),
      frames,
      style: host.styleTable.vector(gesture.type, options.style),
      cues: gestureCues(host.rig, gesture, frames) as Float64Array,
      startPose:
        options.startPose === undefined ? null : checkStartPose(host.rig, options.startPose),
      heading,
      hold,
      follow,
    };
    if (queue && this.active) {
      this.queue.push(pending);
      return gesture;
    }
    const interrupted = this.active !== null || this.turn !== null;
    if (this.active) this.emit(this.active, true);
    this.activate(pending, interrupted);
    return gesture;
  }

  private activate(p: Pending, interrupted = false): void {
    // What the character shows now, before a start pose replaces it: an interrupted gesture
    // relaxes from it.
    if (interrupted) this.beginFade(RELAX_FRAMES, this.pose);
    else this.fadeLeft = 0;
    this.blendStart = interrupted;
    if (p.startPose) {
      this.stance.set(p.startPose);
      this.pose.set(p.startPose);
      this.previousPose.set(p.startPose);
      this.displayPose.set(p.startPose);
      describeLocalPose(this.host.rig, this.pose, this.description);
    }
    // Turns from wherever the character faces now, at the rate it turns: an interrupted turn is
    // taken up from there, and one that no longer needs to turn comes to rest.
    const rate = this.turn ? this.heading - this.previousHeading : 0;
    const to = p.heading ?? this.heading;
    this.turn =
      to === this.heading && rate === 0
        ? null
        : new TurnMotion(this.host.rig, this.heading, to, rate, this.turn !== null, p.frames);
    if (this.turn && this.turn.frames === 0) this.turn = null;
    // The models' first pose may be far from the pose a turn leaves (the stance with the turn's
    // layer): blended in, as after an interruption.
    if (this.turn && this.turn.overlapFrom > 0) this.blendStart = true;
    this.active = {
      ...p,
      t: 0,
      turnFrames: this.turn?.frames ?? 0,
      turned: 0,
      holdAt: holdStep(p.frames),
      held: 0,
      error: null,
    };
    this.shoulder = p.follow ? shoulderRestPosition(this.host.rig, p.gesture.arm) : null;
    this.fresh = true;
  }

  /** The heading once the active and queued gestures are done. */
  private plannedHeading(): number {
    for (let k = this.queue.length - 1; k >= 0; k--) {
      const h = this.queue[k].heading;
      if (h !== null) return h;
    }
    return this.active?.heading ?? this.heading;
  }

  /**
   * @internal at a step: true where the active gesture is still turning and this step turns it
   * (the models are not stepped for it); false where it gestures.
   */
  turnStep(): boolean {
    const a = this.active;
    const m = this.turn;
    if (!a || !m || a.turned >= a.turnFrames) return false;
    a.turned += 1;
    this.heading = m.heading(a.turned);
    this.legWeight = m.legWeight(a.turned);
    if (a.turned > m.overlapFrom) {
      // The models step; finishStep lays the turn over them (its last step lays nothing).
      if (a.turned >= a.turnFrames) this.endTurn();
      return false;
    }
    // Turning alone: the stance with the turn laid over it, relaxed into from what was shown.
    this.pose.set(this.stance);
    m.layer(this.pose, a.turned);
    this.fade();
    describeLocalPose(this.host.rig, this.pose, this.description);
    if (a.turned >= a.turnFrames) this.endTurn();
    return true;
  }

  private endTurn(): void {
    this.turn = null;
    this.legWeight = 0;
  }

  /** A blend from `from` over the next `frames` steps. */
  private beginFade(frames: number, from: Float64Array): void {
    this.fadeFrom.set(from);
    this.fadeFresh = true;
    this.fadeFrames = this.fadeLeft = frames;
  }

  /**
   * One step of the blend, if one runs: the offset from the pose the blend started from, a
   * share of it that falls smoothly to none, laid over the pose. The pose keeps its own motion
   * and only the jump to it is spread out.
   */
  private fade(): void {
    if (this.fadeLeft <= 0) return;
    const joints = this.turnJoints,
      pose = this.pose,
      d = this.fadeFrom;
    if (this.fadeFresh) {
      this.fadeFresh = false;
      for (let i = 0; i < joints.length; i++) {
        const o = joints[i] * 4;
        inv(_q, 0, pose, o);
        mul(d, o, _q, 0, d, o);
      }
    }
    const k = this.fadeFrames - this.fadeLeft + 1;
    this.fadeLeft -= 1;
    const w = 1 - smoothstep(k / (this.fadeFrames + 1));
    for (let i = 0; i < joints.length; i++) {
      const o = joints[i] * 4;
      applyFraction(pose, o, pose, o, d, o, w);
    }
  }

  /**
   * @internal at the first step of a gesture: its start action (the pose reached by then,
   * encoded and clamped) with its condition written, for the pool to reset the models' state
   * with; null at later steps. Taken at the step, not at the call, so that a gesture begun
   * while a step is in flight starts from the pose that step reaches.
   */
  takeStart(): Float32Array | null {
    const a = this.active;
    if (!a || !this.fresh) return null;
    this.fresh = false;
    // After turning alone the pose carries the turn's layer: the models start from the stance
    // under it (and the first poses are blended in from what was shown).
    const turnedAlone = this.turn !== null && this.turn.overlapFrom > 0;
    startAction(
      this.host.codec,
      a.startPose ?? (turnedAlone ? this.stance : this.pose),
      this.start,
    );
    this.host.conditionLayout.write(this.condition, a.style, this.start, a.cues);
    return this.start;
  }

  /**
   * @internal whether the step in flight may set the pose: not where a gesture that starts from
   * a given pose began meanwhile (that pose stays until the gesture's own first step).
   */
  get takesStep(): boolean {
    return !(this.fresh && this.active?.startPose);
  }

  /** @internal before a step: the latest pose becomes the one displays interpolate from. */
  beginStep(): void {
    this.previousPose.set(this.pose);
    this.previousHeading = this.heading;
  }

  /** @internal after a step: ends a finished gesture (with its event) and starts the next queued one. */
  advance(): void {
    const a = this.active;
    if (!a || a.t < a.frames) return;
    this.emit(a, false);
    this.active = null;
    const next = this.queue.shift();
    if (next) this.activate(next);
  }

  /**
   * @internal displayPose = the last two stepped poses blended by `fraction` in [0, 1], over
   * the joints a step moves (the others hold the stance in all three poses).
   */
  interpolate(fraction: number): void {
    const f = Math.min(1, Math.max(0, fraction));
    this.displayHeading = this.previousHeading + (this.heading - this.previousHeading) * f;
    if (fraction >= 1) this.displayPose.set(this.pose);
    else if (fraction <= 0) this.displayPose.set(this.previousPose);
    else blendPoses(this.previousPose, this.pose, fraction, this.displayPose, this.turnJoints);
  }

  /**
   * @internal at each step the models take of the active gesture: reads a moving target (while
   * the point reaches), then advances its progress.
   */
  progressStep(): void {
    const a = this.active!;
    if (a.follow && a.t < a.holdAt) this.follow(a);
    a.t += 1;
  }

  /**
   * @internal at a step, before the models': true where the active point holds and this step
   * is one of its hold (the models are not stepped for it: HoldPose shows the hold); false
   * where the models step it. A moving target is read first: one that fails ends the hold.
   */
  holdStep(): boolean {
    const a = this.active;
    if (!a || a.gesture.type !== 'point' || a.t !== a.holdAt || a.held >= a.hold) return false;
    if (a.follow) this.follow(a);
    if (a.held >= a.hold) return false;
    const rig = this.host.rig;
    const hold = (this.holdPose ??= new HoldPose(rig, this.host.aimCorrection));
    if (a.held === 0) hold.begin(this.pose, a.gesture.target);
    a.held += 1;
    const g = a.gesture;
    hold.hold(this.pose, this.description, g.arm, g.target, a.held, rig.fps, a.t / a.frames);
    return true;
  }

  /**
   * @internal after a step of the models: where the point held and its target moved meanwhile,
   * the release's first poses keep some of the hold's swing of the arm (HoldPose.release).
   */
  finishStep(): void {
    const a = this.active;
    if (!a || !this.takesStep) return;
    this.turnLayer(a);
    if (a.held === 0 || !this.holdPose || a.gesture.type !== 'point') return;
    const g = a.gesture;
    const k = a.t - a.holdAt;
    const fps = this.host.rig.fps;
    this.holdPose.release(this.pose, this.description, g.arm, g.target, k, fps, a.t / a.frames);
  }

  /**
   * After the models' step: the turn laid over their pose while it still turns, and the first
   * poses after a turn or an interruption blended in from the pose shown before them.
   */
  private turnLayer(a: ActiveGesture): void {
    if (a.t === 1 && this.blendStart) {
      this.blendStart = false;
      this.beginFade(START_FRAMES, this.previousPose);
    }
    const m = this.turn;
    if (!m && this.fadeLeft <= 0) return;
    if (m) m.layer(this.pose, a.turned);
    this.fade();
    describeLocalPose(this.host.rig, this.pose, this.description);
  }

  /**
   * The moving target now, into the gesture's target (the root frame of its heading) and its
   * objective's direction. A target that cannot be read, or that has gone behind the character
   * or to its shoulder, is followed no further: the hold ends there and the point runs on to its
   * end at the last target, its end event carrying the error.
   */
  private follow(a: ActiveGesture): void {
    const p = this.followed;
    try {
      const w = a.follow!.read();
      const c = Math.cos(a.heading ?? 0),
        s = Math.sin(a.heading ?? 0);
      p[0] = w[0] * c - w[2] * s;
      p[1] = w[1];
      p[2] = w[0] * s + w[2] * c;
      this.aimDirection(p);
    } catch (err) {
      a.error = err instanceof Error ? err : new Error(String(err));
      a.follow = null;
      a.hold = a.held;
      return;
    }
    if (a.gesture.type !== 'point') return;
    // The gesture's own array (pointGesture's copy), updated in place.
    const target = a.gesture.target as number[];
    for (let k = 0; k < 3; k++) target[k] = p[k];
    for (let k = 0; k < 3; k++) a.head[2 + k] = this.direction[k];
  }

  /** The unit vector from the pointing shoulder's rest position to `p`, as pointGesture checks it. */
  private aimDirection(p: Float64Array): void {
    const s = this.shoulder!,
      d = this.direction;
    for (let k = 0; k < 3; k++) d[k] = p[k] - s[k];
    const n = Math.hypot(d[0], d[1], d[2]);
    if (n < 1e-3)
      throw new Error('point: the target moved to the shoulder: no direction to point in');
    for (let k = 0; k < 3; k++) d[k] /= n;
    if (d[2] < -0.35) throw new Error('point: the target moved behind the character');
  }

  private emit(a: ActiveGesture, interrupted: boolean): void {
    const e = {
      gesture: a.gesture,
      frames: a.t + a.held,
      heldFrames: a.held,
      turnFrames: a.turned,
      interrupted,
      error: a.error,
    };
    for (const l of this.listeners) l(e);
  }
}
