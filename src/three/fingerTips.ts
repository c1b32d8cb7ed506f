/**
 * Index fingertips for characters whose fingers end at HandIndex3 (VRoid conversions, some
 * Ready Player Me exports): the finger is measured and aimed from Index1 to its tip, so where a
 * character has no HandIndex4 a tip node is added under its HandIndex3, at rest on the line of the
 * last segment (Index2 to Index3) carried on by the canonical rig's distal-to-middle length ratio.
 * A child of Index3, it follows the last joint's bend as a real Index4 would.
 */
import { Object3D, Vector3 } from 'three';
import type { Rig } from '../rig/rig.ts';

/** The name a tip node added here carries in its userData, so a later binding knows it for one. */
export const EXTENDED_TIP = 'rlanimateExtendedTip';

const SIDES = ['Left', 'Right'] as const;

/** How far the tip lies past Index3, as a fraction of Index2 to Index3: the canonical rig's. */
export function distalRatio(rig: Rig, side: 'Left' | 'Right'): number {
  const length = (name: string) =>
    new Vector3().fromArray(rig.offsets, rig.index(`${side}Hand${name}`) * 3).length();
  return length('Index4') / length('Index3');
}

/**
 * Adds a tip under each hand's Index3 where `bones` (rig joint name to node, in the character's
 * rest pose, world matrices current) has Index2 and Index3 but no Index4; puts it into `bones`.
 * Returns the rig joints added. `prefix` is the character's bone-name prefix, so the tip is
 * named as its own bones are.
 */
export function extendFingerTips(rig: Rig, bones: Map<string, Object3D>, prefix: string): string[] {
  const added: string[] = [];
  for (const side of SIDES) {
    const tipJoint = `${side}HandIndex4`;
    const middle = bones.get(`${side}HandIndex2`);
    const last = bones.get(`${side}HandIndex3`);
    if (bones.has(tipJoint) || !middle || !last) continue;
    const from = middle.getWorldPosition(new Vector3());
    const to = last.getWorldPosition(new Vector3());
    const tipWorld = to.clone().add(to.clone().sub(from).multiplyScalar(distalRatio(rig, side)));
    const tip = new Object3D();
    tip.name = `${prefix}${tipJoint}`;
    tip.userData[EXTENDED_TIP] = true;
    tip.position.copy(last.worldToLocal(tipWorld));
    last.add(tip);
    tip.updateMatrixWorld(true);
    bones.set(tipJoint, tip);
    added.push(tipJoint);
  }
  return added;
}
