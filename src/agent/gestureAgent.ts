/**
 * One agent of a pool: its current gesture and queue, its condition, its poses and its events.
 * A gesture starts from the agent's current pose (or from a pose the caller gives), with the
 * models' recurrent state reset; the pool steps it (agent/pool.ts).
 */
import type { ActionCodec } from '../rig/codec.ts';
import { gestureCues } from '../rig/cues.ts';
import { describeLocalPose } from '../rig/description.ts';
import { gestureHead, pointDirection, type Arm, type Gesture } from '../rig/objective.ts';
import { blendPoses } from '../rig/pose.ts';
import type { Rig } from '../rig/rig.ts';
import type { ConditionLayout } from './condition.ts';
import { checkStartPose, startAction } from './startPose.ts';
import type { StyleTable } from './styles.ts';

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
  /** Root frame, metres. */
  target: ArrayLike<number>;
  /** Defaults to the side the target is on (the character's left is +X). */
  arm?: Arm;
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
  const t = target;
  if (!t || t.length !== 3 || !Array.from(t).every(Number.isFinite))
    throw new Error(
      `point: target must be three finite numbers, not ${JSON.stringify(Array.from(t ?? []))}`,
    );
  const side = arm ?? (t[0] >= 0 ? 'left' : 'right');
  if (pointDirection(rig, t, side)[2] < -0.35)
    throw new Error(
      'point: the target is behind the character; turn the character to face it first',
    );
  return { type: 'point', target: Array.from(t), arm: side };
}

export interface GestureEnd {
  gesture: Gesture;
  frames: number;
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
}

export interface ActiveGesture extends Pending {
  /** Steps taken, 0..frames. */
  t: number;
}

export class GestureAgent {
  /** Local rotations [J * 4] of the canonical rig after the latest step, display layers applied. */
  readonly pose: Float64Array;
  /** What a binding shows: between the last two stepped poses, by the time into the next step (pool.update). */
  readonly displayPose: Float64Array;
  /** The real description d' [42] of `pose`. */
  readonly description = new Float64Array(42);
  /** The pose the joints outside the action are taken from: restPose, or the last start pose given. */
  readonly stance: Float64Array;
  /** The current gesture's condition row c [C]. */
  readonly condition: Float32Array;
  active: ActiveGesture | null = null;
  private readonly previousPose: Float64Array;
  private readonly start = new Float32Array(45);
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

  /** Points at a target (root frame, metres). Interrupts the current gesture unless queued. */
  point(options: PointOptions, queue = false): Gesture {
    return this.begin(
      pointGesture(this.host.rig, options.target, options.arm),
      options.frames ?? this.host.defaultFrames.point,
      options,
      queue,
    );
  }

  /** Waves with one arm, exaggeration in [0, 1]. Interrupts the current gesture unless queued. */
  wave(options: WaveOptions, queue = false): Gesture {
    return this.begin(
      { type: 'wave', arm: options.arm, exaggeration: options.exaggeration },
      options.frames ?? this.host.defaultFrames.wave,
      options,
      queue,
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
    this.active = { ...p, t: 0 };
    this.fresh = true;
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
    if (fraction >= 1) this.displayPose.set(this.pose);
    else if (fraction <= 0) this.displayPose.set(this.previousPose);
    else
      blendPoses(this.previousPose, this.pose, fraction, this.displayPose, this.host.movingJoints);
  }

  private emit(a: ActiveGesture, interrupted: boolean): void {
    const e = { gesture: a.gesture, frames: a.t, interrupted };
    for (const l of this.listeners) l(e);
  }
}
