/**
 * One agent of a pool: its current gesture and queue, its condition, its poses and its events.
 * A gesture starts from the agent's current pose (or from a pose the caller gives), with the
 * models' recurrent state reset; the pool steps it (agent/pool.ts).
 */
import { ACTION_SIZE, type ActionCodec } from '../rig/codec.ts';
import { gestureCues } from '../rig/cues.ts';
import { DESCRIPTION_SIZE, describeLocalPose } from '../rig/description.ts';
import { gestureHead, pointDirection, type Arm, type Gesture } from '../rig/objective.ts';
import { blendPoses } from '../rig/pose.ts';
import type { Rig } from '../rig/rig.ts';
import type { ConditionLayout } from './condition.ts';
import { checkStartPose, startAction } from './startPose.ts';
import type { StyleTable } from './styles.ts';
import { Turn, toHeadingFrame, turnFor } from './turning.ts';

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
  /** The embedder's root frame (the character's at heading 0), metres. */
  target: ArrayLike<number>;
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

/** A value as a reader would write it: NaN and Infinity as themselves, not JSON's null. */
export function shown(value: unknown): string {
  if (typeof value === 'number') return String(value);
  if (Array.isArray(value) || ArrayBuffer.isView(value))
    return `[${Array.from(value as ArrayLike<unknown>, shown).join(', ')}]`;
  if (value === undefined || typeof value === 'function') return String(value);
  try {
    return JSON.stringify(value) ?? String(value);
  } catch {
    return String(value);
  }
}

function checkTarget(t: ArrayLike<number>): ArrayLike<number> {
  const numbers =
    (Array.isArray(t) || ArrayBuffer.isView(t)) && (t as ArrayLike<unknown>).length === 3;
  if (!numbers || !Array.from(t).every((v) => typeof v === 'number' && Number.isFinite(v)))
    throw new Error(`point: target must be three finite numbers, not ${shown(t)}`);
  return t;
}

function checkOptions(call: 'point' | 'wave', options: unknown, example: string): void {
  if (typeof options !== 'object' || options === null || Array.isArray(options))
    throw new Error(`${call}: options must be an object such as ${example}, not ${shown(options)}`);
}

export interface GestureEnd {
  gesture: Gesture;
  /** The gesture's own steps taken, the turn before a point apart. */
  frames: number;
  /** The steps spent turning before a point (0 where it did not turn). */
  turnFrames: number;
  interrupted: boolean;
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
}

export interface ActiveGesture extends Pending {
  /** Steps taken, 0..frames. */
  t: number;
  /** Steps of the turn before the gesture (0 where none), and those taken. */
  turnFrames: number;
  turned: number;
}

export class GestureAgent {
  /** Local rotations [J * 4] of the canonical rig after the latest step, display layers applied. */
  readonly pose: Float64Array;
  /** What a binding shows: between the last two stepped poses, by the time into the next step (pool.update). */
  readonly displayPose: Float64Array;
  /** The real description d' [DESCRIPTION_SIZE] of `pose`. */
  readonly description = new Float64Array(DESCRIPTION_SIZE);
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
  private previousHeading = 0;
  private turn: Turn | null = null;
  private readonly previousPose: Float64Array;
  private readonly start = new Float32Array(ACTION_SIZE);
  /** The active gesture has not been stepped yet: its start and condition are still to be taken. */
  private fresh = false;
  private queue: Pending[] = [];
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
  }

  /**
   * Points at a target (the embedder's root frame, metres), turning to it first where
   * `options.turn` is set and it is far round. Interrupts the current gesture unless queued.
   * The gesture's target is in the root frame of the heading it is made from.
   */
  point(options: PointOptions, queue = false): Gesture {
    checkOptions('point', options, '{ target: [x, y, z] }');
    const t = checkTarget(options.target);
    // A queued point starts where the gestures before it leave the character facing.
    const from = queue && this.active ? this.plannedHeading() : this.heading;
    const here = toHeadingFrame(t, from);
    const turn = options.turn === true ? turnFor(this.host.rig, here) : 0;
    const heading = from + turn;
    const arm = options.arm ?? (turn > 0 ? 'left' : turn < 0 ? 'right' : undefined);
    const target = turn === 0 ? here : toHeadingFrame(t, heading);
    return this.begin(
      pointGesture(this.host.rig, target, arm),
      options.frames ?? this.host.defaultFrames.point,
      options,
      queue,
      heading,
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
    );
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
    this.queue = [];
  }

  get busy(): boolean {
    return this.active !== null;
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
    };
    if (queue && this.active) {
      this.queue.push(pending);
      return gesture;
    }
    if (this.active) this.emit(this.active, true);
    this.activate(pending);
    return gesture;
  }

  private activate(p: Pending): void {
    if (p.startPose) {
      this.stance.set(p.startPose);
      this.pose.set(p.startPose);
      this.previousPose.set(p.startPose);
      this.displayPose.set(p.startPose);
      describeLocalPose(this.host.rig, this.pose, this.description);
    }
    // Turns from wherever the character faces now: an interrupted turn is taken up from there.
    this.turn =
      p.heading === null || p.heading === this.heading
        ? null
        : new Turn(this.heading, p.heading, this.host.rig.fps);
    this.active = { ...p, t: 0, turnFrames: this.turn?.frames ?? 0, turned: 0 };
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
    if (!a || !this.turn || a.turned >= a.turnFrames) return false;
    a.turned += 1;
    this.heading = this.turn.at(a.turned);
    if (a.turned >= a.turnFrames) this.turn = null;
    return true;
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
    startAction(this.host.codec, a.startPose ?? this.pose, this.start);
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
    else
      blendPoses(this.previousPose, this.pose, fraction, this.displayPose, this.host.movingJoints);
  }

  private emit(a: ActiveGesture, interrupted: boolean): void {
    const e = { gesture: a.gesture, frames: a.t, turnFrames: a.turned, interrupted };
    for (const l of this.listeners) l(e);
  }
}
