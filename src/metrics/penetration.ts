/**
 * Arms into the torso, with capsules on the rig: the same definitions as torso_penetration and
 * segment_distance in training/rlanimate/penetration.py.
 */
import { COLLAR, ELBOW, INDEX, SIDE, WRIST } from './joints.ts';
import { FRAME_SIZE, checkMinFrames, type PositionSequence } from './sequence.ts';

/**
 * Capsule radii (metres): about a 1.75 m adult's chest half-depth, forearm and hand. No Mixamo
 * reference clip makes them overlap: at its nearest, the closest clip leaves 3.4 cm between them,
 * the median clip 12.5 cm.
 */
export const TORSO_RADIUS_M = 0.11; // about the hips-to-collars line
export const FOREARM_RADIUS_M = 0.04; // elbow to wrist
export const HAND_RADIUS_M = 0.035; // wrist to index base
/** A segment shorter than this is a point. */
export const SEGMENT_POINT_M = 1e-12;

const LIMBS = [
  { limb: 'forearm', start: ELBOW, end: WRIST, radius: FOREARM_RADIUS_M },
  { limb: 'hand', start: WRIST, end: INDEX, radius: HAND_RADIUS_M },
] as const;

const ARMS = ['left', 'right'] as const;
const clamp01 = (v: number) => Math.min(1, Math.max(0, v));

/** segmentDistance over twelve coordinates: p1, q1, p2, q2. */
function segmentGap(
  p1x: number,
  p1y: number,
  p1z: number,
  q1x: number,
  q1y: number,
  q1z: number,
  p2x: number,
  p2y: number,
  p2z: number,
  q2x: number,
  q2y: number,
  q2z: number,
): number {
  const d1x = q1x - p1x,
    d1y = q1y - p1y,
    d1z = q1z - p1z;
  const d2x = q2x - p2x,
    d2y = q2y - p2y,
    d2z = q2z - p2z;
  const rx = p1x - p2x,
    ry = p1y - p2y,
    rz = p1z - p2z;
  const a = d1x * d1x + d1y * d1y + d1z * d1z,
    b = d1x * d2x + d1y * d2y + d1z * d2z,
    c = d1x * rx + d1y * ry + d1z * rz;
  const e = d2x * d2x + d2y * d2y + d2z * d2z,
    f = d2x * rx + d2y * ry + d2z * rz;
  const point = SEGMENT_POINT_M * SEGMENT_POINT_M;
  const denom = a * e - b * b;
  let s = denom > 1e-12 * a * e ? clamp01((b * f - c * e) / denom) : 0;
  const t = e > point ? clamp01((b * s + f) / e) : 0;
  s = a > point ? clamp01((b * t - c) / a) : 0;
  const gx = rx + d1x * s - d2x * t,
    gy = ry + d1y * s - d2y * t,
    gz = rz + d1z * s - d2z * t;
  return Math.sqrt(gx * gx + gy * gy + gz * gz);
}

/**
 * The closest distance between segments p1-q1 and p2-q2.
 *
 * Minimises |p1 + s d1 - p2 - t d2| over s, t in [0, 1], with d1 = q1 - p1, d2 = q2 - p2,
 * r = p1 - p2, a = d1.d1, b = d1.d2, c = d1.r, e = d2.d2, f = d2.r (after Ericson, Real-Time
 * Collision Detection, 5.1.9): s = clamp((b f - c e) / (a e - b^2)), or 0 when the segments are
 * parallel (a e - b^2 <= 1e-12 a e); then t = clamp((b s + f) / e), the point of the second
 * nearest to the first's; then s = clamp((b t - c) / a), the first's nearest to that. Segments
 * taken as parallel are off by up to about their length times the sine of their angle (1e-6). A
 * segment shorter than SEGMENT_POINT_M is taken as its first end (s or t = 0).
 */
export function segmentDistance(
  p1: ArrayLike<number>,
  q1: ArrayLike<number>,
  p2: ArrayLike<number>,
  q2: ArrayLike<number>,
): number {
  return segmentGap(
    p1[0],
    p1[1],
    p1[2],
    q1[0],
    q1[1],
    q1[2],
    p2[0],
    p2[1],
    p2[2],
    q2[0],
    q2[1],
    q2[2],
  );
}

/** How deep an arm goes into the torso, and where it comes nearest. */
export interface TorsoPenetration {
  /** max(0, the deepest overlap of the capsules), metres */
  depthM: number;
  /** The frame of the deepest overlap (of the nearest approach when none overlaps). */
  frame: number;
  arm: 'left' | 'right';
  limb: 'forearm' | 'hand';
}

/**
 * Arms into the torso, with capsules on the rig.
 *
 * The torso is the segment from the hips (the root frame's origin) to the midpoint of the two
 * collars (joints 0 and 5), radius TORSO_RADIUS_M; per arm the forearm (elbow to wrist,
 * FOREARM_RADIUS_M) and the hand (wrist to index base, HAND_RADIUS_M). The overlap of the torso
 * with a limb is TORSO_RADIUS_M + r_limb - d, d their segments' closest distance
 * (segmentDistance); depthM = max(0, max over frames, arms and limbs of the overlap). The first
 * (frame, then left before right, then forearm before hand) of equal overlaps is named.
 */
export function torsoPenetration(x: PositionSequence): TorsoPenetration {
  checkMinFrames(x, 'positions', 1);
  const d = x.data;
  let deepest = -Infinity;
  const out: TorsoPenetration = { depthM: 0, frame: 0, arm: 'left', limb: 'forearm' };
  for (let t = 0; t < x.frames; t++) {
    const o = t * FRAME_SIZE;
    const l = o + (SIDE.left + COLLAR) * 3,
      r = o + (SIDE.right + COLLAR) * 3;
    const nx = (d[l] + d[r]) / 2,
      ny = (d[l + 1] + d[r + 1]) / 2,
      nz = (d[l + 2] + d[r + 2]) / 2;
    for (const arm of ARMS) {
      for (const { limb, start, end, radius } of LIMBS) {
        const a = o + (SIDE[arm] + start) * 3,
          b = o + (SIDE[arm] + end) * 3;
        const gap = segmentGap(
          0,
          0,
          0,
          nx,
          ny,
          nz,
          d[a],
          d[a + 1],
          d[a + 2],
          d[b],
          d[b + 1],
          d[b + 2],
        );
        const overlap = TORSO_RADIUS_M + radius - gap;
        if (overlap > deepest) {
          deepest = overlap;
          out.frame = t;
          out.arm = arm;
          out.limb = limb;
        }
      }
    }
  }
  out.depthM = Math.max(0, deepest);
  return out;
}

/** How deep (metres) a forearm or hand goes into the torso at worst; torsoPenetration says where. */
export function torsoPenetrationM(x: PositionSequence): number {
  return torsoPenetration(x).depthM;
}
