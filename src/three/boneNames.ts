/**
 * Finds the canonical rig's joints in a loaded character or animation, whatever the file calls
 * them. Mixamo's bones carry a prefix that differs between files (`mixamorig:Hips`,
 * `mixamorig1Hips`, `mixamorig6:Hips`, `LowManHips`, plain `Hips`); some of Mixamo's older
 * characters use other schemes: `Spine_01`, `Shoulder_L`, `IndexFinger_01` (its legacy auto-rig)
 * or 3ds Max Biped names (`TP_L_UpperArm`, `Bip01 L Finger1`). Each scheme maps a name, less the
 * shared prefix, to a rig joint; the prefix and scheme that find most joints win.
 */
import type { Object3D } from 'three';

const PREFIX = /^(?:.*[:|])?mixamorig\d*[:_]?|^.*:/i;

/** The bare Mixamo name: `mixamorig:LeftHand` -> `LeftHand`. */
export function canonicalBoneName(name: string): string {
  return name.replace(PREFIX, '');
}

type Side = 'Left' | 'Right';
const SIDE: Record<string, Side> = { L: 'Left', R: 'Right' };
const FINGERS = ['Thumb', 'Index', 'Middle', 'Ring', 'Pinky'];

const LEGACY_LIMBS: Record<string, string> = {
  Clavicle: 'Shoulder',
  Shoulder: 'Arm',
  Elbow: 'ForeArm',
  Hand: 'Hand',
  UpperLeg: 'UpLeg',
  LowerLeg: 'Leg',
  Ankle: 'Foot',
  Ball: 'ToeBase',
  Toes: 'Toe_End',
};
const LEGACY_CENTRE: Record<string, string> = {
  Hips: 'Hips',
  Spine_01: 'Spine',
  Spine_02: 'Spine1',
  Spine_03: 'Spine2',
  Neck: 'Neck',
  Head: 'Head',
};
const LEGACY_FINGERS: Record<string, string> = {
  Thumb: 'Thumb',
  IndexFinger: 'Index',
  Finger: 'Middle',
};
const BIPED_LIMBS: Record<string, string> = {
  Clavicle: 'Shoulder',
  UpperArm: 'Arm',
  Forearm: 'ForeArm',
  Hand: 'Hand',
  Thigh: 'UpLeg',
  Calf: 'Leg',
  Foot: 'Foot',
  Toe0: 'ToeBase',
};
const BIPED_CENTRE: Record<string, string> = {
  Pelvis: 'Hips',
  Spine: 'Spine',
  Spine1: 'Spine1',
  Spine2: 'Spine2',
  Neck: 'Neck',
  Head: 'Head',
};

/** A naming scheme: the rig joint for a bare name, given the side of the hand it hangs under. */
type Scheme = (bare: string, handSide: Side | null) => string | null;

const schemes: Record<string, { root: string; name: Scheme }> = {
  mixamo: { root: 'Hips', name: (bare) => bare },
  'mixamo-legacy': {
    root: 'Hips',
    name: (bare, handSide) => {
      if (bare in LEGACY_CENTRE) return LEGACY_CENTRE[bare];
      let m = /^([A-Za-z]+)_([LR])$/.exec(bare);
      if (m && m[1] in LEGACY_LIMBS) return SIDE[m[2]] + LEGACY_LIMBS[m[1]];
      // Finger names carry no side; the right hand's copies get a trailing 1 (Thumb_011).
      m = /^(Thumb|IndexFinger|Finger)_0(\d)1?$/.exec(bare);
      if (m && handSide) return `${handSide}Hand${LEGACY_FINGERS[m[1]]}${m[2]}`;
      return null;
    },
  },
  biped: {
    root: 'Pelvis',
    name: (bare) => {
      if (bare in BIPED_CENTRE) return BIPED_CENTRE[bare];
      let m = /^([LR])[ _]([A-Za-z]+0?)$/.exec(bare);
      if (m && m[2] in BIPED_LIMBS) return SIDE[m[1]] + BIPED_LIMBS[m[2]];
      m = /^([LR])[ _]Finger([0-4])([12]?)$/.exec(bare);
      if (m) return `${SIDE[m[1]]}Hand${FINGERS[Number(m[2])]}${Number(m[3] || 0) + 1}`;
      return null;
    },
  },
};

export interface SkeletonMatch {
  scheme: string;
  /** The name prefix the file's bones share ('mixamorig:', 'mixamorig1', 'TP_', ''). */
  prefix: string;
  /** The node per rig joint (in `joints` order), undefined where the file has none. */
  nodes: (Object3D | undefined)[];
}

/**
 * Maps `joints` onto the nodes under `root`. The first node of a name in depth-first order wins,
 * as three.js's PropertyBinding binds animation tracks. Returns null when no scheme finds a root.
 */
export function findSkeleton(joints: readonly string[], root: Object3D): SkeletonMatch | null {
  const all: Object3D[] = [];
  const first = new Set<Object3D>();
  const seen = new Set<string>();
  root.traverse((o) => {
    all.push(o);
    if (o.name && !seen.has(o.name)) {
      seen.add(o.name);
      first.add(o);
    }
  });
  const wanted = new Map(joints.map((j, k) => [j, k]));
  let best: SkeletonMatch | null = null;
  let bestCount = 0;
  for (const [scheme, { root: rootName, name }] of Object.entries(schemes)) {
    const prefixes = new Set(
      [...first]
        .filter((o) => o.name.endsWith(rootName))
        .map((o) => o.name.slice(0, -rootName.length)),
    );
    for (const prefix of prefixes) {
      const nodes: (Object3D | undefined)[] = joints.map(() => undefined);
      const sideOf = new Map<Object3D, Side | null>();
      let count = 0;
      for (const o of all) {
        const parentSide = o.parent ? (sideOf.get(o.parent) ?? null) : null;
        let joint: string | null = null;
        if (first.has(o) && o.name.startsWith(prefix))
          joint = name(o.name.slice(prefix.length), parentSide);
        const k = joint === null ? undefined : wanted.get(joint);
        if (k !== undefined && !nodes[k]) {
          nodes[k] = o;
          count++;
        }
        const side = joint === 'LeftHand' ? 'Left' : joint === 'RightHand' ? 'Right' : parentSide;
        sideOf.set(o, side);
      }
      if (count > bestCount) [best, bestCount] = [{ scheme, prefix, nodes }, count];
    }
  }
  return best;
}
