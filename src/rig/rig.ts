/**
 * The canonical rig (docs/contract.md, "The rig"), read from rig/canonical-rig.json, the same
 * file the Python side reads. Joint names are Mixamo's without prefix; offsets are in world axes
 * of an identity-rest T-pose; quaternions are [w, x, y, z].
 */
import rigJson from '../../rig/canonical-rig.json';
import { normalize } from './quat.ts';

export interface RigFile {
  sha256: string;
  format: string;
  version: number;
  height: number;
  rootHeight: number;
  fps: number;
  joints: string[];
  parents: number[];
  offsets: number[][];
  neutral: number[][];
  actionJoints: string[];
  descriptionJoints: string[];
  effectors: { name: string; joint: string; axis: number[] }[];
  pointingArm: { left: string; right: string };
  objective: {
    typeCode: { point: number; wave: number };
    armCode: { left: number; right: number };
  };
  defaultRanges: number[][][];
}

export interface Rig {
  readonly sha256: string;
  readonly joints: readonly string[];
  readonly parents: Int32Array;
  /** [J * 3] metres. */
  readonly offsets: Float64Array;
  /** [J * 4] neutral local rotations. */
  readonly neutral: Float64Array;
  readonly actionJoints: Int32Array;
  readonly descriptionJoints: Int32Array;
  readonly effectorJoints: Int32Array;
  /** [4 * 3] each effector's forward axis in its joint's frame. */
  readonly effectorAxes: Float64Array;
  /** [15 * 3 * 2] default codec ranges, lo then hi per component. */
  readonly defaultRanges: Float64Array;
  readonly pointingArm: { readonly left: number; readonly right: number };
  readonly typeCode: { readonly point: number; readonly wave: number };
  readonly armCode: { readonly left: number; readonly right: number };
  readonly fps: number;
  readonly rootHeight: number;
  readonly height: number;
  index(name: string): number;
}

export function parseRig(file: RigFile): Rig {
  if (file.format !== 'rlanimate-rig')
    throw new Error(`not an rlanimate rig: format ${file.format}`);
  const joints = file.joints;
  const lookup = new Map(joints.map((n, i) => [n, i] as const));
  const index = (name: string): number => {
    const i = lookup.get(name);
    if (i === undefined) throw new Error(`rig has no joint named '${name}'`);
    return i;
  };
  file.parents.forEach((p, i) => {
    if (p < -1 || p >= i) throw new Error(`rig joint '${joints[i]}': parent ${p} must precede it`);
  });
  return {
    sha256: file.sha256,
    joints,
    parents: Int32Array.from(file.parents),
    offsets: Float64Array.from(file.offsets.flat()),
    neutral: normalizedQuaternions(file.neutral),
    actionJoints: Int32Array.from(file.actionJoints.map(index)),
    descriptionJoints: Int32Array.from(file.descriptionJoints.map(index)),
    effectorJoints: Int32Array.from(file.effectors.map((e) => index(e.joint))),
    effectorAxes: Float64Array.from(file.effectors.flatMap((e) => e.axis)),
    defaultRanges: Float64Array.from(file.defaultRanges.flat(2)),
    pointingArm: { left: index(file.pointingArm.left), right: index(file.pointingArm.right) },
    typeCode: file.objective.typeCode,
    armCode: file.objective.armCode,
    fps: file.fps,
    rootHeight: file.rootHeight,
    height: file.height,
    index,
  };
}

function normalizedQuaternions(qs: number[][]): Float64Array {
  const out = Float64Array.from(qs.flat());
  for (let o = 0; o < out.length; o += 4) normalize(out, o, out, o);
  return out;
}

/** The rig every model of this project is trained and run on. */
export const canonicalRig: Rig = parseRig(rigJson as RigFile);

/** The text the rig's sha256 is taken over: the file less its own "sha256" line (as rig.py). */
export function rigHashInput(text: string): string {
  return text.replace(/\r\n/g, '\n').replace(/\n "sha256": "[0-9a-f]{64}",/, '');
}
