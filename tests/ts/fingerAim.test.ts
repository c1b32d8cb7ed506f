/**
 * Finger aim (three/fingerAim.ts) on a character of other proportions than the canonical rig's: a
 * mannequin with a longer right forearm and index finger, so that bound to a pose whose canonical
 * finger is on a target its own misses. The finish puts its own finger on the target, turns by
 * the agent's share of the pose, and leaves alone a wave and a point still far from its target.
 */
import { Vector3 } from 'three';
import { describe, expect, it } from 'vitest';
import { FINGER_RAY } from '../../src/agent/aimCorrection.ts';
import type { GestureAgent } from '../../src/agent/gestureAgent.ts';
import { aimArm } from '../../src/rig/aim.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import type { Gesture } from '../../src/rig/objective.ts';
import { FingerAim, MixamoBinding, createMannequin } from '../../src/three/index.ts';

const TARGET = [-0.6, 0.5, 1.6];
const point: Gesture = { type: 'point', arm: 'right', target: TARGET };

/** The canonical pose with the right arm's visible finger on TARGET. */
function aimedPose(): Float64Array {
  const pose = Float64Array.from(rig.neutral);
  aimArm(rig, pose, 'Right', rig.pointingArm.right, TARGET, 40, 0.01, FINGER_RAY);
  return pose;
}

/** A mannequin with a forearm and an index finger a third longer, bound. */
function character() {
  const m = createMannequin(rig);
  for (const name of ['RightHand', 'RightHandIndex2'])
    m.getObjectByName(`mixamorig:${name}`)!.position.multiplyScalar(1.35);
  const binding = new MixamoBinding(rig, m);
  // The mannequin stands with its hips at the rig's height: the agent's frame is the world's,
  // lifted by it.
  const toWorld = (t: ArrayLike<number>, out: Vector3) =>
    out.set(t[0], t[1] + rig.rootHeight, t[2]);
  return { m, binding, aim: new FingerAim(binding, toWorld) };
}

function errorDeg(binding: MixamoBinding): number {
  binding.root.updateMatrixWorld(true);
  const base = binding.worldPosition('RightHandIndex1', new Vector3());
  const tip = binding.worldPosition('RightHandIndex4', new Vector3());
  const target = new Vector3(TARGET[0], TARGET[1] + rig.rootHeight, TARGET[2]);
  return (tip.sub(base).angleTo(target.sub(base)) * 180) / Math.PI;
}

const upperArm = (binding: MixamoBinding) =>
  binding.joints.find((b) => b.joint === rig.pointingArm.right)!.bone.quaternion.toArray();

describe('FingerAim', () => {
  it("puts the character's own finger on the target where the canonical finger is on it", () => {
    const { binding, aim } = character();
    const pose = aimedPose();
    binding.update(pose);
    const before = errorDeg(binding);
    expect(aim.apply(pose, point, 0, 1, 0.5)).toBe(1);
    const after = errorDeg(binding);
    console.log(`finger aim: ${before.toFixed(2)} deg before, ${after.toFixed(3)} deg after`);
    expect(before).toBeGreaterThan(0.4);
    expect(after).toBeLessThan(0.1);
  });

  it('turns by the share of the pose that is the agent’s', () => {
    const { binding, aim } = character();
    const pose = aimedPose();
    binding.update(pose);
    const before = errorDeg(binding);
    expect(aim.apply(pose, point, 0, 0.5, 0.5)).toBe(0.5);
    expect(errorDeg(binding)).toBeGreaterThan(before * 0.3);
    expect(errorDeg(binding)).toBeLessThan(before * 0.7);
  });

  it('leaves a wave, and a point whose canonical finger is still far off, as bound', () => {
    const { binding, aim } = character();
    const pose = aimedPose();
    binding.update(pose);
    const bound = upperArm(binding);
    expect(aim.apply(pose, { type: 'wave', arm: 'right', exaggeration: 0.5 }, 0, 1, 0.5)).toBe(0);
    expect(aim.apply(pose, point, 0, 0, 0.5)).toBe(0);
    expect(upperArm(binding)).toEqual(bound);
    const resting = Float64Array.from(rig.neutral); // the arm hangs, far from the target
    binding.update(resting);
    const hanging = upperArm(binding);
    expect(aim.apply(resting, point, 0, 1, 0.5)).toBe(0);
    expect(upperArm(binding)).toEqual(hanging);
  });
});

describe("MixamoBinding: the agent's frame and show(agent)", () => {
  /** The longer-armed mannequin, 1.2 times the rig's size, standing away from the origin, turned. */
  function placed() {
    const m = createMannequin(rig);
    for (const name of ['RightHand', 'RightHandIndex2'])
      m.getObjectByName(`mixamorig:${name}`)!.position.multiplyScalar(1.35);
    m.scale.setScalar(1.2);
    m.position.set(0.5, 0, -0.3);
    m.rotation.y = 0.3;
    m.updateMatrixWorld(true);
    return { m, binding: new MixamoBinding(rig, m) };
  }

  it('puts a world point in the agent frame, from the hips and at the rig’s size, and back', () => {
    const { binding } = placed();
    const hips = binding.worldPosition('Hips', new Vector3());
    binding.targetFromWorld(hips).forEach((v) => expect(v).toBeCloseTo(0, 9));
    // 1.2 m ahead of the character as bound is 1 m of the rig, whatever heading it has turned to.
    binding.applyHeading(0.8);
    const ahead = new Vector3(Math.sin(0.3), 0, Math.cos(0.3)).multiplyScalar(1.2).add(hips);
    const t = binding.targetFromWorld(ahead);
    [0, 0, 1].forEach((v, k) => expect(t[k]).toBeCloseTo(v, 9));
    const p = new Vector3(-0.4, 1.7, 2.1);
    const back = binding.targetToWorld(binding.targetFromWorld(p), new Vector3());
    expect(back.distanceTo(p)).toBeLessThan(1e-9);
  });

  it('show(agent) poses the character and finishes the point on its own finger', () => {
    const { binding } = placed();
    const pose = aimedPose();
    const agent = {
      rig,
      displayPose: pose,
      displayHeading: 0,
      active: { gesture: point, heading: 0, t: 15, frames: 30, turned: 0, turnFrames: 0 },
    } as unknown as GestureAgent;
    const target = binding.targetToWorld(TARGET, new Vector3());
    const ownError = () => {
      binding.root.updateMatrixWorld(true);
      const base = binding.worldPosition('RightHandIndex1', new Vector3());
      const tip = binding.worldPosition('RightHandIndex4', new Vector3());
      return (tip.sub(base).angleTo(target.clone().sub(base)) * 180) / Math.PI;
    };
    binding.update(pose, 0);
    const bound = ownError();
    binding.show(agent);
    const shown = ownError();
    console.log(`show(agent): ${bound.toFixed(2)} deg posed alone, ${shown.toFixed(3)} deg shown`);
    expect(bound).toBeGreaterThan(0.4);
    expect(shown).toBeLessThan(0.1);
    // While the point still turns to its target, the finish waits.
    binding.show({ ...agent, active: { ...agent.active!, turnFrames: 10 } } as GestureAgent);
    expect(ownError()).toBeCloseTo(bound, 6);
  });
});
