/**
 * Gestures over an idle (three/gestureLayer.ts) and what it rests on: the binding read back
 * (MixamoBinding.read, the inverse of update), canonical poses as a character's AnimationClip
 * (poseClip) and the procedural idle (breathingIdle), on the mannequin and on real characters (X
 * Bot, Y Bot, a Ready Player Me and a VRoid avatar).
 */
import { AnimationMixer, Object3D, Vector3 } from 'three';
import { describe, expect, it } from 'vitest';
import { fkRig } from '../../src/rig/fk.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { foldHips } from '../../src/rig/pose.ts';
import { mul } from '../../src/rig/quat.ts';
import {
  GestureLayer,
  MixamoBinding,
  breathingIdle,
  createMannequin,
  poseClip,
} from '../../src/three/index.ts';
import {
  TEST_CHARACTERS,
  charactersMissing,
  readCharacterInNode,
} from '../support/characterFiles.ts';
import { itNeeding } from '../support/skips.ts';
import { idleStance, loadTiny } from './tinyAgent.ts';

/** Largest angle (degrees) between two poses' joint rotations, over `joints` (all by default). */
function worstAngleDeg(a: ArrayLike<number>, b: ArrayLike<number>, joints?: number[]): number {
  let worst = 0;
  for (const j of joints ?? rig.joints.map((_, k) => k)) {
    const o = j * 4;
    const dot = Math.abs(
      a[o] * b[o] + a[o + 1] * b[o + 1] + a[o + 2] * b[o + 2] + a[o + 3] * b[o + 3],
    );
    worst = Math.max(worst, (2 * Math.acos(Math.min(1, dot)) * 180) / Math.PI);
  }
  return worst;
}

/** Global rotations [J * 4] of a local pose. */
function globals(pose: Float64Array): Float64Array {
  const g = new Float64Array(pose.length);
  rig.parents.forEach((p, j) => {
    if (p < 0) g.set(pose.subarray(j * 4, j * 4 + 4), j * 4);
    else mul(g, j * 4, g, p * 4, pose, j * 4);
  });
  return g;
}

const stance = idleStance();
const idle = breathingIdle(rig, stance);

describe('MixamoBinding.read', () => {
  it('inverts update on the mannequin', () => {
    const m = createMannequin(rig);
    const binding = new MixamoBinding(rig, m);
    binding.update(idle[40]);
    expect(
      worstAngleDeg(binding.read(new Float64Array(rig.joints.length * 4)), idle[40]),
    ).toBeLessThan(1e-4);
  });

  for (const c of TEST_CHARACTERS)
    itNeeding(charactersMissing, `inverts update on ${c.name} (${c.file})`, async () => {
      const binding = new MixamoBinding(rig, await readCharacterInNode(c.path));
      binding.update(idle[100]);
      const back = binding.read(new Float64Array(rig.joints.length * 4), stance);
      const bound = binding.joints.map((j) => j.joint);
      expect(worstAngleDeg(back, idle[100], bound)).toBeLessThan(1e-3);
    });

  it('gives the fallback rotation for joints the character lacks', () => {
    const m = createMannequin(rig);
    const hand = m.getObjectByName('mixamorig:LeftHand')!;
    hand.remove(...hand.children.filter((c) => c.name.includes('Index'))); // no left index finger
    const binding = new MixamoBinding(rig, m);
    expect(binding.missing).toContain('LeftHandIndex2');
    const back = binding.read(new Float64Array(rig.joints.length * 4), stance);
    const j = rig.index('LeftHandIndex2') * 4;
    expect(Array.from(back.subarray(j, j + 4))).toEqual(Array.from(stance.subarray(j, j + 4)));
  });
});

describe('breathingIdle and poseClip', () => {
  it('loops, moves a few centimetres and keeps the feet planted', () => {
    expect(worstAngleDeg(idle[0], idle[idle.length - 1])).toBeLessThan(1e-4);
    const at = (pose: Float64Array, name: string) => {
      const p = fkRig(rig, pose).positions;
      const k = rig.index(name) * 3;
      return new Vector3(p[k], p[k + 1], p[k + 2]);
    };
    const spans = (name: string) => {
      const path = idle.map((pose) => at(pose, name));
      return Math.max(...path.map((p) => p.distanceTo(path[0])));
    };
    expect(spans('Head')).toBeGreaterThan(0.01);
    expect(spans('Head')).toBeLessThan(0.06);
    expect(spans('LeftHand')).toBeGreaterThan(0.01);
    expect(spans('LeftFoot')).toBeLessThan(0.005);
  });

  it('plays through an AnimationMixer as the poses it was made from', () => {
    const m = createMannequin(rig);
    const binding = new MixamoBinding(rig, m);
    const clip = poseClip(binding, idle, rig.fps, 'idle');
    expect(clip.duration).toBeCloseTo((idle.length - 1) / rig.fps, 6);
    const mixer = new AnimationMixer(m);
    mixer.clipAction(clip).play();
    mixer.update(50 / rig.fps);
    const back = binding.read(new Float64Array(rig.joints.length * 4));
    expect(worstAngleDeg(back, idle[50])).toBeLessThan(0.01);
  });

  it('refuses a motion of one pose, or poses of the wrong size', () => {
    const binding = new MixamoBinding(rig, createMannequin(rig));
    expect(() => poseClip(binding, [idle[0]], 30, 'x')).toThrow(/2 or more poses/);
    expect(() => poseClip(binding, [idle[0], new Float64Array(8)], 30, 'x')).toThrow(
      /pose 1 has 8/,
    );
  });
});

describe('GestureLayer', () => {
  /** A mannequin idling under the layer, and a second one idling alone on the same clock. */
  async function setUp() {
    const pool = await loadTiny();
    const agent = pool.agents[0];
    const idling = () => {
      const m = createMannequin(rig);
      const binding = new MixamoBinding(rig, m);
      const mixer = new AnimationMixer(m);
      mixer.clipAction(poseClip(binding, idle, rig.fps, 'idle')).play();
      const read = () => binding.read(new Float64Array(rig.joints.length * 4));
      return { m, binding, mixer, read };
    };
    const { m, binding, mixer, read: shown } = idling();
    const reference = idling();
    const layer = new GestureLayer(binding, mixer, agent);
    /** One display frame at 60 Hz. */
    const frame = async () => {
      await pool.update(1 / 60);
      layer.update(1 / 60);
      reference.mixer.update(1 / 60);
    };
    return { pool, agent, m, binding, layer, shown, idleAlone: reference.read, frame };
  }

  it('shows the clip alone while no gesture runs', async () => {
    const { layer, shown, frame } = await setUp();
    for (let k = 0; k < 30; k++) await frame();
    expect(layer.weight).toBe(0);
    // 30 frames at 60 Hz: half a second into the idle, frame 15 of its 30 fps poses.
    expect(worstAngleDeg(shown(), idle[15])).toBeLessThan(0.01);
  });

  it('starts from the shown pose, blends in over blendSeconds, hands back to the idle', async () => {
    const { agent, layer, shown, idleAlone, frame, m, binding } = await setUp();
    for (let k = 0; k < 20; k++) await frame();
    const before = shown();
    layer.wave({ arm: 'right', exaggeration: 0.7, frames: 40 });
    // The agent starts from the pose on screen (hips folded into the spine and legs).
    const folded = new Float64Array(before.length);
    foldHips(rig, before, folded);
    const moving = Array.from(agent.movingJoints);
    expect(worstAngleDeg(agent.displayPose, folded, moving)).toBeLessThan(1e-3);
    const weights: number[] = [];
    const hands: Vector3[] = [];
    while (agent.busy) {
      await frame();
      weights.push(layer.weight);
      m.updateMatrixWorld(true);
      hands.push(binding.worldPosition('RightHand', new Vector3()));
    }
    // 0.25 s of the gesture, 7.5 steps: 15 frames at 60 Hz to reach the agent's full weight, in
    // steps of a fraction of it.
    const full = weights.findIndex((w) => w === 1);
    expect(full).toBeGreaterThan(12);
    expect(full).toBeLessThan(18);
    for (let k = 1; k < weights.length; k++)
      expect(Math.abs(weights[k] - weights[k - 1])).toBeLessThan(0.25);
    // The first frames move the hand by millimetres: the gesture starts where the idle was.
    expect(hands[1].distanceTo(hands[0])).toBeLessThan(0.01);
    expect(Math.max(...hands.map((p) => p.distanceTo(hands[0])))).toBeGreaterThan(0.02); // the tiny agent's wave shows
    expect(weights.at(-1)).toBeLessThan(0.2); // falling over the gesture's last steps
    for (let k = 0; k < 30 && layer.weight > 0; k++) await frame();
    expect(layer.weight).toBe(0);
    await frame();
    // Handed back: every bone is the idle's again, fingers and eyes included.
    expect(worstAngleDeg(shown(), idleAlone())).toBeLessThan(1e-3);
  });

  it('lays the agent over the spine, arms and head at full weight; legs and hips keep the clip', async () => {
    const { agent, layer, shown, idleAlone, frame } = await setUp();
    layer.point({ target: [0.6, 0.4, 1.5], frames: 60 });
    for (let k = 0; k < 40; k++) await frame(); // 20 steps: past the blend, before its end
    expect(layer.weight).toBe(1);
    const now = shown();
    const upper = ['Spine', 'Spine2', 'Head', 'LeftArm', 'LeftForeArm', 'RightHand'].map((n) =>
      rig.index(n),
    );
    expect(worstAngleDeg(globals(now), globals(agent.displayPose), upper)).toBeLessThan(1e-3);
    const legs = ['Hips', 'LeftUpLeg', 'RightLeg'].map((n) => rig.index(n));
    expect(worstAngleDeg(now, idleAlone(), legs)).toBeLessThan(1e-3);
    // The idle's hips sway under the agent's upper body: its hips are not at rest.
    expect(worstAngleDeg(now, stance, [rig.index('Hips')])).toBeGreaterThan(0.1);
  });

  it('shows the legs stepping while the agent turns, and a click during the turn keeps the stance', async () => {
    const { agent, layer, shown, idleAlone, frame } = await setUp();
    layer.point({ target: [2, 0.3, 0.1], frames: 40, turn: true });
    const kept = Float64Array.from(agent.stance);
    const knee = [rig.index('LeftLeg'), rig.index('RightLeg')];
    let stepped = 0;
    for (let k = 0; k < 50; k++) {
      await frame();
      stepped = Math.max(stepped, worstAngleDeg(shown(), idleAlone(), knee));
    }
    expect(agent.turning).toBe(true);
    expect(agent.legWeight).toBeGreaterThan(0);
    expect(stepped).toBeGreaterThan(5); // the knees bend as the turn's, not the idle's
    layer.point({ target: [-2, 0.3, -0.5], frames: 40, turn: true });
    expect(worstAngleDeg(agent.stance, kept)).toBeLessThan(1e-3);
    while (agent.busy) await frame();
    for (let k = 0; k < 30; k++) await frame();
    expect(agent.legWeight).toBe(0);
    const legs = ['LeftUpLeg', 'LeftLeg', 'RightLeg'].map((n) => rig.index(n));
    expect(worstAngleDeg(shown(), idleAlone(), legs)).toBeLessThan(1e-3); // handed back to the idle
  });

  it('poses the character in the clip as it is made, so a gesture begun at once starts from the clip', async () => {
    const pool = await loadTiny();
    const m = createMannequin(rig); // in its bind pose, the T
    const binding = new MixamoBinding(rig, m);
    const mixer = new AnimationMixer(m);
    mixer.clipAction(poseClip(binding, idle, rig.fps, 'idle')).play();
    const layer = new GestureLayer(binding, mixer, pool.agents[0]);
    expect(worstAngleDeg(layer.shownPose(), idle[0])).toBeLessThan(0.01);
    layer.wave({ arm: 'right', exaggeration: 0.5 });
    const arm = rig.index('LeftArm');
    expect(worstAngleDeg(pool.agents[0].stance, stance, [arm])).toBeLessThan(1);
  });

  it('refuses a blend time that is not positive', async () => {
    const { binding, agent } = await setUp();
    const mixer = new AnimationMixer(new Object3D());
    expect(() => new GestureLayer(binding, mixer, agent, { blendSeconds: 0 })).toThrow(
      /blendSeconds/,
    );
  });
});
