/**
 * A small procedural idle around a stance, for a character with no idle clip: the chest rises
 * and falls (a breath every 4 s), the hips sway from side to side (every 8 s) with the legs
 * counter-turned so the feet stay planted, the spine and head take back part of the sway, and the
 * hanging arms swing a little with it. One loop of whole cycles, so it repeats seamlessly.
 */
import { exp, mul } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';

export interface BreathingIdleOptions {
  /** Loop length, seconds (default 8: two breaths and one sway). */
  seconds?: number;
  /** Scales every amplitude (default 1). */
  amplitude?: number;
}

const DEG = Math.PI / 180;
/** Breaths and sways per loop. */
const BREATHS = 2;
const SWAYS = 1;

/** Poses [J * 4] at the rig's frame rate, first and last equal, around `stance` (a local pose). */
export function breathingIdle(
  rig: Rig,
  stance: ArrayLike<number>,
  options: BreathingIdleOptions = {},
): Float64Array[] {
  const { seconds = 8, amplitude = 1 } = options;
  if (stance.length !== rig.joints.length * 4)
    throw new Error(
      `breathingIdle: the stance has ${stance.length} numbers, not ${rig.joints.length * 4}`,
    );
  if (!(seconds >= 1) || !(amplitude >= 0))
    throw new Error('breathingIdle: seconds must be >= 1 and amplitude >= 0');
  const frames = Math.round(seconds * rig.fps) + 1;
  const j = (name: string) => rig.index(name);
  const q = new Float64Array(4);
  const v = new Float64Array(3);
  /** pose[joint] = exp(axis * angle) * pose[joint]: a turn in the parent's frame. */
  const turn = (pose: Float64Array, joint: number, x: number, y: number, z: number) => {
    v[0] = x * amplitude;
    v[1] = y * amplitude;
    v[2] = z * amplitude;
    exp(q, 0, v, 0);
    mul(pose, joint * 4, q, 0, pose, joint * 4);
  };
  return Array.from({ length: frames }, (_, t) => {
    const phase = t / (frames - 1);
    const breath = Math.sin(2 * Math.PI * BREATHS * phase);
    const sway = Math.sin(2 * Math.PI * SWAYS * phase);
    const pose = Float64Array.from(stance);
    // Sway: the hips roll and turn a little; the legs turn back so the feet stay put.
    const roll = 2 * DEG * sway,
      yaw = 1.2 * DEG * sway;
    turn(pose, j('Hips'), 0, yaw, roll);
    for (const leg of ['LeftUpLeg', 'RightUpLeg']) turn(pose, j(leg), 0, -yaw, -roll);
    turn(pose, j('Spine'), 0, -0.3 * yaw, -0.3 * roll);
    // Breath: the chest lifts back and up, the head nods back against it.
    turn(pose, j('Spine1'), -0.8 * DEG * breath, 0, 0);
    turn(pose, j('Spine2'), -0.6 * DEG * breath, 0, 0);
    turn(pose, j('Neck'), 0.6 * DEG * breath, 0, -0.2 * roll);
    turn(pose, j('Head'), 0.5 * DEG * breath, -0.4 * yaw, 0);
    // Arms: the collars rise with the breath, the upper arms swing with the sway.
    turn(pose, j('LeftShoulder'), 0, 0, 0.8 * DEG * breath);
    turn(pose, j('RightShoulder'), 0, 0, -0.8 * DEG * breath);
    turn(pose, j('LeftArm'), 2.2 * DEG * sway, 0, 0);
    turn(pose, j('RightArm'), -2.2 * DEG * sway, 0, 0);
    return pose;
  });
}
