/**
 * The three.js binding: canonical poses land on the mannequin and on real characters (Mixamo's X
 * Bot and Y Bot, a Ready Player Me and a VRoid avatar); a finger that ends at HandIndex3 is given
 * a tip along its last segment.
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Object3D, Vector3 } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { FBXLoader } from 'three/examples/jsm/loaders/FBXLoader.js';
import { describe, expect, it } from 'vitest';
import { pointingApex, drawPointingStyle } from '../../src/data/procedural/pointing.ts';
import { wavePose, drawWavingStyle } from '../../src/data/procedural/waving.ts';
import { SeededRandom } from '../../src/data/random.ts';
import { canonicalRig as rig, fkRig } from '../../src/rig/index.ts';
import { MixamoBinding, canonicalBoneName, createMannequin } from '../../src/three/index.ts';
import { distalRatio } from '../../src/three/fingerTips.ts';
import {
  TEST_CHARACTERS,
  charactersMissing as testCharactersMissing,
  readCharacterInNode,
} from '../support/characterFiles.ts';
import { clipsMissing, fileMissing, mixamo } from '../support/mixamoData.ts';
import { describeNeeding } from '../support/skips.ts';
import { loadTiny } from './tinyAgent.ts';

const shared = join(mixamo, 'characters');
const charactersMissing = clipsMissing ?? fileMissing(shared);

const poses = {
  point: pointingApex(rig, [0.9, 0.6, 1.6], drawPointingStyle(new SeededRandom(2))).pose,
  wave: wavePose(rig, 0.7, drawWavingStyle(new SeededRandom(3))),
};

function direction(binding: MixamoBinding, from: string, to: string): Vector3 {
  const a = binding.worldPosition(from, new Vector3());
  return binding.worldPosition(to, new Vector3()).sub(a).normalize();
}

function canonicalDirection(pose: Float64Array, from: string, to: string): Vector3 {
  const p = fkRig(rig, pose).positions;
  const i = rig.index(from) * 3,
    j = rig.index(to) * 3;
  return new Vector3(p[j] - p[i], p[j + 1] - p[i + 1], p[j + 2] - p[i + 2]).normalize();
}

const SEGMENTS: [string, string][] = [
  ['LeftArm', 'LeftForeArm'],
  ['LeftForeArm', 'LeftHand'],
  ['RightArm', 'RightForeArm'],
  ['Spine2', 'Neck'],
];

function expectFollows(root: Object3D, pose: Float64Array, toleranceDeg: number): void {
  const binding = new MixamoBinding(rig, root);
  binding.update(pose);
  root.updateMatrixWorld(true);
  for (const [a, b] of SEGMENTS) {
    const angle =
      (direction(binding, a, b).angleTo(canonicalDirection(pose, a, b)) * 180) / Math.PI;
    expect(angle, `${a} -> ${b}`).toBeLessThan(toleranceDeg);
  }
}

describe('bone names', () => {
  it.each([
    ['mixamorig:LeftHand', 'LeftHand'],
    ['mixamorig1LeftHand', 'LeftHand'],
    ['mixamorig6:LeftHand', 'LeftHand'],
    ['mixamorig_LeftHand', 'LeftHand'],
    ['LeftHand', 'LeftHand'],
    ['Armature|mixamorig:Hips', 'Hips'],
  ])('%s -> %s', (name, want) => expect(canonicalBoneName(name)).toBe(want));
});

describe('MixamoBinding on the mannequin', () => {
  it('reproduces canonical FK exactly', () => {
    const m = createMannequin(rig);
    const binding = new MixamoBinding(rig, m);
    binding.update(poses.point);
    m.updateMatrixWorld(true);
    const p = fkRig(rig, poses.point).positions;
    for (const name of ['LeftHand', 'LeftHandIndex1', 'RightHand', 'Head']) {
      const w = binding.worldPosition(name, new Vector3());
      const j = rig.index(name) * 3;
      expect(w.distanceTo(new Vector3(p[j], p[j + 1] + rig.rootHeight, p[j + 2]))).toBeLessThan(
        1e-5,
      );
    }
  });
  it('allocates nothing per frame: the heap grows by under 4 bytes an update, where one object an update shows', () => {
    const m = createMannequin(rig);
    const binding = new MixamoBinding(rig, m);
    const frames = [poses.wave, poses.point];
    const updates = 4000;
    const kept: Float64Array[] = new Array(updates);
    // Heap growth per update over a run of updates; a collection mid-run can only lower it, so
    // the median of five runs stands, and the control shows the measure sees one small object.
    const growth = (allocate: boolean) => {
      const runs: number[] = [];
      for (let r = 0; r < 5; r++) {
        const before = process.memoryUsage().heapUsed;
        for (let k = 0; k < updates; k++) {
          binding.update(frames[k & 1]);
          if (allocate) kept[k] = new Float64Array(1);
        }
        runs.push((process.memoryUsage().heapUsed - before) / updates);
      }
      return runs.sort((a, b) => a - b)[2];
    };
    growth(false); // warm up: the first calls compile
    const control = growth(true);
    const bound = growth(false);
    expect(control, 'the measure sees one Float64Array(1) an update').toBeGreaterThan(40);
    expect(bound).toBeLessThan(4);
  });
  it('shows an agent’s displayPose: between its last two stepped poses, at 60 Hz', async () => {
    const pool = await loadTiny();
    const agent = pool.agents[0];
    const m = createMannequin(rig);
    const binding = new MixamoBinding(rig, m);
    const stepped: Float64Array[] = [];
    pool.onStep(() => stepped.push(Float64Array.from(agent.pose)));
    agent.wave({ arm: 'left', exaggeration: 0.8, frames: 40 });
    for (let k = 0; k < 20; k++) await pool.update(1 / 60); // ten steps, the last just run
    await pool.update(1 / 60); // half a step on: no step, halfway between the last two
    binding.update(agent.displayPose);
    m.updateMatrixWorld(true);
    const hand = (pose: Float64Array) => {
      const p = fkRig(rig, pose).positions;
      const j = rig.index('LeftHand') * 3;
      return new Vector3(p[j], p[j + 1] + rig.rootHeight, p[j + 2]);
    };
    const shown = binding.worldPosition('LeftHand', new Vector3());
    expect(shown.distanceTo(hand(agent.displayPose))).toBeLessThan(1e-5);
    const [a, b] = stepped.slice(-2).map(hand);
    expect(stepped).toHaveLength(10);
    expect(a.distanceTo(b)).toBeGreaterThan(1e-4);
    // Near the middle of the hand's move between the two steps.
    const between = hand(agent.displayPose).distanceTo(a.clone().lerp(b, 0.5));
    expect(between).toBeLessThan(0.1 * a.distanceTo(b));
  });
  it('turns the character by a heading, keeping a rotation its page gave it', () => {
    const m = createMannequin(rig);
    const binding = new MixamoBinding(rig, m);
    const ahead = () => {
      m.updateMatrixWorld(true);
      const d = m.getWorldDirection(new Vector3());
      return Math.atan2(d.x, d.z);
    };
    binding.update(poses.point, Math.PI / 2);
    expect(ahead()).toBeCloseTo(Math.PI / 2, 9); // +Z turned toward +X
    m.rotateY(0.3); // the page's own turn
    binding.update(poses.point, Math.PI / 2 + 0.2);
    expect(ahead()).toBeCloseTo(Math.PI / 2 + 0.5, 9);
    binding.update(poses.point); // no heading: the root is left alone
    expect(ahead()).toBeCloseTo(Math.PI / 2 + 0.5, 9);
    expect(() => binding.applyHeading(Number.NaN)).toThrow(/heading must be a finite number/);
  });
  it('refuses a skeleton that is not Mixamo', () => {
    expect(() => new MixamoBinding(rig, new Object3D())).toThrow(
      /not a Mixamo character: no bone named Hips/,
    );
  });
});

describeNeeding(
  charactersMissing,
  'MixamoBinding on real characters (../shared/mixamo/characters)',
  () => {
    const file = (name: string) => {
      const path = join(shared, name);
      if (!existsSync(path)) throw new Error(`${path} is missing`);
      const b = readFileSync(path);
      return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
    };
    it.each(['x-bot-038bf1ee.fbx', 'y-bot-6aa32108.fbx'])(
      '%s (FBX) follows the canonical pose',
      (name) => {
        const root = new FBXLoader().parse(file(name), '');
        for (const pose of Object.values(poses)) expectFollows(root, pose, 3);
      },
    );
    it('xbot-002f8d26.glb (GLB) follows the canonical pose', async () => {
      const gltf = await new GLTFLoader().parseAsync(file('xbot-002f8d26.glb'), '');
      for (const pose of Object.values(poses)) expectFollows(gltf.scene, pose, 3);
    });
  },
);

describe('fingers that end at HandIndex3', () => {
  const withoutIndex4 = () => {
    const m = createMannequin(rig);
    for (const side of ['Left', 'Right']) {
      const tip = m.getObjectByName(`mixamorig:${side}HandIndex4`)!;
      tip.removeFromParent();
    }
    return m;
  };
  it('get a tip where Index4 would be: on the mannequin without Index4, at canonical FK in every pose', () => {
    const m = withoutIndex4();
    const binding = new MixamoBinding(rig, m);
    expect(binding.extendedTips).toEqual(['LeftHandIndex4', 'RightHandIndex4']);
    expect(binding.missing).not.toContain('LeftHandIndex4');
    for (const pose of Object.values(poses)) {
      binding.update(pose);
      m.updateMatrixWorld(true);
      const p = fkRig(rig, pose).positions;
      for (const name of ['LeftHandIndex4', 'RightHandIndex4']) {
        const j = rig.index(name) * 3;
        const want = new Vector3(p[j], p[j + 1] + rig.rootHeight, p[j + 2]);
        expect(binding.worldPosition(name, new Vector3()).distanceTo(want), name).toBeLessThan(
          1e-5,
        );
      }
    }
  });
  it('are extended once: a second binding of the same character binds the tip already added', () => {
    const m = withoutIndex4();
    const first = new MixamoBinding(rig, m);
    const second = new MixamoBinding(rig, m);
    expect(second.extendedTips).toEqual(first.extendedTips);
    let tips = 0;
    m.traverse((o) => (tips += o.name.endsWith('HandIndex4') ? 1 : 0));
    expect(tips).toBe(2);
  });
  it('leave a character with Index4 as it is', () => {
    expect(new MixamoBinding(rig, createMannequin(rig)).extendedTips).toEqual([]);
  });
});

describeNeeding(
  testCharactersMissing,
  'MixamoBinding on X Bot, Y Bot, the Ready Player Me and the VRoid avatar',
  () => {
    it.each(TEST_CHARACTERS)('$name ($file) binds and follows the canonical pose', async (c) => {
      const root = await readCharacterInNode(c.path);
      const binding = new MixamoBinding(rig, root);
      // Every joint that points and waves: the arms, both hands' index fingers, the spine.
      for (const side of ['Left', 'Right'])
        for (const joint of ['Arm', 'ForeArm', 'Hand', 'HandIndex1', 'HandIndex2', 'HandIndex3'])
          expect(binding.missing, c.name).not.toContain(side + joint);
      expect(binding.extendedTips).toEqual(c.noIndex4 ? ['LeftHandIndex4', 'RightHandIndex4'] : []);
      for (const pose of Object.values(poses)) expectFollows(root, pose, 3);
    });
    it('the VRoid avatar: each tip lies on the line of Index2 to Index3 at rest, the canonical ratio past it, under Index3', async () => {
      const root = await readCharacterInNode(TEST_CHARACTERS[3].path);
      const binding = new MixamoBinding(rig, root);
      root.updateMatrixWorld(true);
      for (const side of ['Left', 'Right'] as const) {
        const at = (j: string) => binding.worldPosition(`${side}Hand${j}`, new Vector3());
        const [middle, last, tip] = [at('Index2'), at('Index3'), at('Index4')];
        const segment = last.clone().sub(middle);
        const past = tip.clone().sub(last);
        expect((segment.angleTo(past) * 180) / Math.PI, side).toBeLessThan(1e-3);
        expect(past.length() / segment.length()).toBeCloseTo(distalRatio(rig, side), 6);
        const bone = (j: string) => binding.joints.find((b) => rig.joints[b.joint] === j)!.bone;
        expect(bone(`${side}HandIndex4`).parent).toBe(bone(`${side}HandIndex3`));
      }
    });
  },
);
