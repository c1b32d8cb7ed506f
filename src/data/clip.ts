/**
 * The clip format on the canonical rig: 30 fps, the normalised local rotation of every rig
 * joint per frame, the label (the objective it portrays) and where it came from, with the style
 * it shows (which source animation) for a style feature trained on it.
 */
import { createPoseBuffers, fkClosure, fkJoints } from '../rig/fk.ts';
import type { Arm } from '../rig/objective.ts';
import { normalize } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';

export const CLIP_FORMAT = 'rlanimate-clip';
export const CLIP_VERSION = 1;
/** The most frames a gesture may have: the runtime portrays (and eval scores) no longer one. */
export const MAX_FRAMES = 3000;
/** How far from 1 a rotation's norm may be (the clip's 7 decimals are well within it). */
const UNIT_TOLERANCE = 1e-3;

/**
 * How an imported wave's exaggeration was measured, so a reader can recompute it
 * (src/import/waveScale.ts; measure 'wave-swing-height-1'): on the waving arm's raised frames
 * (wrist at least half its farthest from the first frame), the wrist's RMS swing about its
 * 15-frame moving average and its median height above the shoulder, both over the arm's length;
 * each mapped from [lo, hi] to [0, 1] and clamped; the exaggeration is their mean.
 */
export interface ExaggerationScale {
  measure: string;
  swing: { lo: number; hi: number };
  height: { lo: number; hi: number };
}

export type ClipLabel =
  | { type: 'point'; arm: Arm; target: [number, number, number]; frames: number }
  | {
      type: 'wave';
      arm: Arm;
      exaggeration: number;
      frames: number;
      /** The scale of an imported (or re-scaled) wave; procedural waves have none. */
      exaggerationScale?: ExaggerationScale;
    };

export interface ClipProvenance {
  /** Source file, or `procedural:SEED:INDEX` for generated clips. */
  source: string;
  sha256: string | null;
  importer: string;
  /** Augmentation applied, if any (mirror, re-aim, re-scale). */
  augmentation?: string;
  /**
   * The source animation, readable: an imported file's name without its extension
   * ('angry-point-aede3a62': Mixamo's animation name, then the file's hash), 'procedural' for the
   * generator's clips.
   */
  style: string;
  /**
   * The group of near-copies the source belongs to, named after its first member in sorted
   * order (its style): shared by every copy and by every mirrored, re-aimed and re-scaled clip
   * made from one, so a style is learned from a group, not from one file.
   */
  styleGroup: string;
}

export interface Clip {
  format: typeof CLIP_FORMAT;
  version: typeof CLIP_VERSION;
  name: string;
  fps: number;
  rigSha256: string;
  joints: string[];
  label: ClipLabel;
  provenance: ClipProvenance;
  /** [frames][joints][4] local rotations [w, x, y, z]. */
  rotations: number[][][];
}

const DIGITS = 1e7;

/** Builds a clip from per-frame local poses [J * 4], rounding to 7 decimals for compact files. */
export function makeClip(
  rig: Rig,
  name: string,
  frames: Float64Array[],
  label: ClipLabel,
  provenance: ClipProvenance,
): Clip {
  const rotations = frames.map((pose) =>
    rig.joints.map((_, j) =>
      Array.from({ length: 4 }, (_, c) => Math.round(pose[j * 4 + c] * DIGITS) / DIGITS),
    ),
  );
  return {
    format: CLIP_FORMAT,
    version: CLIP_VERSION,
    name,
    fps: rig.fps,
    rigSha256: rig.sha256,
    joints: [...rig.joints],
    label: { ...label, frames: frames.length },
    provenance,
    rotations,
  };
}

/** Checks a parsed clip and returns its frames as local poses [J * 4] (renormalised). */
export function clipPoses(rig: Rig, clip: unknown, name = 'clip'): Float64Array[] {
  const c = clip as Partial<Clip>;
  if (!c || c.format !== CLIP_FORMAT)
    throw new Error(`${name}: not an rlanimate clip (format ${JSON.stringify(c?.format)})`);
  if (c.version !== CLIP_VERSION)
    throw new Error(`${name}: clip version ${c.version} is not ${CLIP_VERSION}`);
  if (c.rigSha256 !== rig.sha256)
    throw new Error(`${name}: made for another rig (sha256 ${c.rigSha256})`);
  if (!c.label || (c.label.type !== 'point' && c.label.type !== 'wave'))
    throw new Error(
      `${name}: unknown gesture type ${JSON.stringify((c.label as { type?: unknown } | undefined)?.type)}`,
    );
  if (!Array.isArray(c.rotations) || c.rotations.length === 0)
    throw new Error(`${name}: has no frames`);
  return c.rotations.map((frame, t) => {
    if (!Array.isArray(frame) || frame.length !== rig.joints.length)
      throw new Error(`${name}: frame ${t} does not hold ${rig.joints.length} joints`);
    const pose = new Float64Array(rig.joints.length * 4);
    frame.forEach((q, j) => {
      if (!Array.isArray(q) || q.length !== 4 || !q.every(Number.isFinite))
        throw new Error(`${name}: frame ${t} joint ${j} is not a finite quaternion`);
      // Renormalised below for the clip's rounding only: a zero or scaled rotation is a fault.
      const norm = Math.hypot(q[0], q[1], q[2], q[3]);
      if (!(Math.abs(norm - 1) <= UNIT_TOLERANCE))
        throw new Error(
          `${name}: frame ${t} joint ${j} (${rig.joints[j]}) is not a unit quaternion [w, x, y, z] (its norm is ${norm})`,
        );
      pose.set(q, j * 4);
      normalize(pose, j * 4, pose, j * 4);
    });
    return pose;
  });
}

/** A clip's index fingertips (HandIndex4) per frame, left then right, in the root frame. */
export function clipFingertips(rig: Rig, clip: Clip): [number, number, number][][] {
  const tips = [rig.index('LeftHandIndex4'), rig.index('RightHandIndex4')];
  const order = fkClosure(rig.parents, tips);
  const buffers = createPoseBuffers(rig.joints.length);
  return clipPoses(rig, clip, clip.name).map((pose) => {
    const p = fkJoints(buffers, pose, rig.offsets, rig.parents, order).positions;
    return tips.map((j) => [p[j * 3], p[j * 3 + 1], p[j * 3 + 2]] as [number, number, number]);
  });
}
