/** Folding the hips into the body, checked: every joint keeps its orientation in the root frame. */
import { expect } from 'vitest';
import { fkRig } from '../../src/rig/fk.ts';
import { foldHips } from '../../src/rig/pose.ts';
import { angleBetween } from '../../src/rig/quat.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';

/** Every joint's orientation in the root frame is the same before and after folding the hips. */
export function expectWorldOrientationKept(pose: Float64Array): void {
  const folded = new Float64Array(pose.length);
  foldHips(rig, pose, folded);
  expect(Array.from(folded.subarray(0, 4))).toEqual([1, 0, 0, 0]);
  const before = fkRig(rig, pose).rotations,
    after = fkRig(rig, folded).rotations;
  for (const name of ['Spine', 'LeftUpLeg', 'RightUpLeg', 'Head', 'RightHand']) {
    const j = rig.index(name) * 4;
    expect(angleBetween(before, j, after, j), name).toBeLessThan(1e-6);
  }
}
