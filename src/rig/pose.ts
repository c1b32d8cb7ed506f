/**
 * Whole-pose helpers over local rotations [J * 4] of the canonical rig: setting a joint as a
 * delta from neutral, blending between poses, mirroring left and right, and folding the hips'
 * rotation into the joints below them.
 */
import { exp, inv, log, mul, type Vec } from './quat.ts';
import type { Rig } from './rig.ts';

const _q = new Float64Array(4);
const _d = new Float64Array(4);
const _v = new Float64Array(3);

export function neutralPose(rig: Rig): Float64Array {
  return Float64Array.from(rig.neutral);
}

/** pose[j] = neutral[j] * exp(v): v the scaled axis-angle delta in the joint's neutral frame. */
export function setDelta(rig: Rig, pose: Vec, joint: number, v: Vec): void {
  exp(_q, 0, v, 0);
  mul(pose, joint * 4, rig.neutral, joint * 4, _q, 0);
}

/** pose[j] = pose[j] * exp(v): a further rotation in the joint's current frame. */
export function rotateLocal(pose: Vec, joint: number, v: Vec): void {
  exp(_q, 0, v, 0);
  mul(pose, joint * 4, pose, joint * 4, _q, 0);
}

/** out = q * exp(w * log(d)): a fraction w of the rotation d, after q (w > 1 extrapolates). */
export function applyFraction(
  out: Vec,
  o: number,
  q: Vec,
  qi: number,
  d: Vec,
  di: number,
  w: number,
): void {
  log(_v, 0, d, di);
  _v[0] *= w;
  _v[1] *= w;
  _v[2] *= w;
  exp(_q, 0, _v, 0);
  mul(out, o, q, qi, _q, 0);
}

/** out[j] = a[j] * exp(s * log(a[j]^-1 b[j])) for every joint; s outside [0, 1] extrapolates. */
export function blendPoses(a: Vec, b: Vec, s: number, out: Vec, joints?: ArrayLike<number>): void {
  const count = joints ? joints.length : a.length / 4;
  for (let k = 0; k < count; k++) {
    const o = (joints ? joints[k] : k) * 4;
    inv(_d, 0, a, o);
    mul(_d, 0, _d, 0, b, o);
    applyFraction(out, o, a, o, _d, 0, s);
  }
}

/** Index of each joint's mirror image (Left <-> Right), itself for centre joints. */
export function mirrorMap(rig: Rig): Int32Array {
  return Int32Array.from(rig.joints, (name) => {
    if (name.startsWith('Left')) return rig.index('Right' + name.slice(4));
    if (name.startsWith('Right')) return rig.index('Left' + name.slice(5));
    return rig.index(name);
  });
}

/**
 * Mirrors a pose through the X = 0 plane: joints swap sides and each rotation (w, x, y, z)
 * becomes (w, x, -y, -z). Valid because the rig's rest pose is itself symmetric.
 */
export function mirrorPose(map: Int32Array, pose: Vec, out: Vec): void {
  for (let j = 0; j < map.length; j++) {
    const s = map[j] * 4,
      o = j * 4;
    out[o] = pose[s];
    out[o + 1] = pose[s + 1];
    out[o + 2] = -pose[s + 2];
    out[o + 3] = -pose[s + 3];
  }
}

const rootJoints = new WeakMap<Int32Array, { root: number; children: Int32Array }>();

/**
 * out = pose with the root's (Hips') local rotation folded into its children (Spine and both
 * UpLegs: child' = hips * child, kept with w >= 0) and the root at identity: every joint keeps
 * its orientation in the root frame. The learned action has no hips, so this is how a clip
 * standing turned, kneeling or sitting keeps its upper body's orientation. `out` may be `pose`.
 * Allocates nothing (after a rig's first call).
 */
export function foldHips(rig: Rig, pose: Vec, out: Vec): void {
  let joints = rootJoints.get(rig.parents);
  if (!joints) {
    const root = rig.parents.indexOf(-1);
    const children = Int32Array.from(rig.joints.keys()).filter((j) => rig.parents[j] === root);
    rootJoints.set(rig.parents, (joints = { root, children }));
  }
  const r = joints.root * 4;
  for (let k = 0; k < 4; k++) _q[k] = pose[r + k];
  if (out !== pose) for (let i = 0; i < pose.length; i++) out[i] = pose[i];
  for (let i = 0; i < joints.children.length; i++) {
    const c = joints.children[i] * 4;
    mul(out, c, _q, 0, pose, c);
    if (out[c] < 0) for (let k = 0; k < 4; k++) out[c + k] = -out[c + k];
  }
  out[r] = 1;
  out[r + 1] = out[r + 2] = out[r + 3] = 0;
}
