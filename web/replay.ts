/**
 * A clip replayed beside the agent: a translucent ghost plays the clip's frames, one per step
 * of the agent portraying the clip's objective from the clip's first frame, and the panel shows
 * the portrayal's score and smoothness against the clip so far.
 */
import { Group, type Scene } from 'three';
import { clipPoses, type Clip, type Gesture, type Rig } from '../src/index.ts';
import {
  SG_WINDOW,
  describeLocalPose,
  positionsFromDescriptions,
  score,
  smoothness,
} from '../src/tools.ts';
import { Ghost } from './characters.ts';
import type { MetricsPanel } from './panel.ts';

/** What a replay asks the agent to do: the clip's objective, from its first frame. */
export type ReplayGesture =
  | {
      type: 'point';
      target: number[];
      arm: 'left' | 'right';
      frames: number;
      startPose: Float64Array;
    }
  | {
      type: 'wave';
      exaggeration: number;
      arm: 'left' | 'right';
      frames: number;
      startPose: Float64Array;
    };

export class ClipReplay {
  private ghost: Ghost | null = null;
  /** The agent's gesture portraying the clip; the ghost stops with it. */
  private gesture: Gesture | null = null;
  private poses: Float64Array[] = [];
  private frame = 0;
  private reference: Float64Array[] = [];
  private generated: Float64Array[] = [];

  constructor(
    private readonly rig: Rig,
    private readonly scene: Scene,
    private readonly panel: MetricsPanel,
  ) {}

  /** Shows `clip`'s ghost at its first frame; returns the gesture for the agent to start. */
  start(clip: Clip): ReplayGesture {
    const poses = clipPoses(this.rig, clip, clip.name);
    this.stop();
    const holder = new Group();
    holder.position.set(-1.1, 0, 0);
    this.ghost = new Ghost(this.rig, holder, poses[0]);
    this.scene.add(holder);
    this.poses = poses;
    this.frame = 0;
    this.reference = [];
    this.generated = [];
    this.panel.setReplay(null, null);
    const l = clip.label;
    const common = { arm: l.arm, frames: poses.length, startPose: poses[0] };
    return l.type === 'point'
      ? { type: 'point', target: l.target, ...common }
      : { type: 'wave', exaggeration: l.exaggeration, ...common };
  }

  /** The agent's gesture that portrays the clip (what the agent returned for start()'s gesture). */
  follow(gesture: Gesture): void {
    this.gesture = gesture;
  }

  /** A gesture of the agent ended: the ghost stops where it is if it was the replay's. */
  ended(gesture: Gesture): void {
    if (gesture === this.gesture) this.gesture = null;
  }

  /** Takes the ghost away. */
  stop(): void {
    if (this.ghost) this.scene.remove(this.ghost.holder);
    this.ghost = null;
    this.gesture = null;
    this.poses = [];
  }

  /** After each step of the agent: the ghost's next frame and the score so far. */
  step(agentDescription: Float64Array): void {
    if (!this.ghost || !this.gesture || this.frame >= this.poses.length) return;
    const pose = this.poses[this.frame++];
    this.ghost.update(pose);
    this.reference.push(Float64Array.from(describeLocalPose(this.rig, pose)));
    this.generated.push(Float64Array.from(agentDescription));
    const gen = positionsFromDescriptions(this.generated),
      ref = positionsFromDescriptions(this.reference);
    this.panel.setReplay(score(gen, ref), gen.frames >= SG_WINDOW ? smoothness(gen, ref) : null);
  }
}
