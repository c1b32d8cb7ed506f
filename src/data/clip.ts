/**
 * The clip format on the canonical rig: 30 fps, the normalised local rotation of every rig
 * joint per frame, the label (the objective it portrays) and where it came from.
 */
import type { Arm } from '../rig/objective.ts';
import { normalize } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';

export const CLIP_FORMAT = 'rlanimate-clip';
export const CLIP_VERSION = 1;

export type ClipLabel =
  | { type: 'point'; arm: Arm; target: [number, number, number]; frames: number }
  | { type: 'wave'; arm: Arm; exaggeration: number; frames: number };

export interface ClipProvenance {
  /** Source file, or `procedural:SEED:INDEX` for generated clips. */
  source: string;
  sha256: string | null;
  importer: string;
  /** Augmentation applied, if any (mirror, re-aim, re-scale). */
  augmentation?: string;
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
      pose.set(q, j * 4);
      normalize(pose, j * 4, pose, j * 4);
    });
    return pose;
  });
}
