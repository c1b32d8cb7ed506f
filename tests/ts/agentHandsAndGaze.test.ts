/**
 * What the agent shows beyond its models' actions, on the tiny fixture agent: hand shapes, the
 * eyes' gaze, the finger's aim correction.
 */
import { describe, expect, it } from 'vitest';
import { AgentPool } from '../../src/agent/index.ts';
import {
  AIM_CREEP_M,
  AIM_NONE_DEG,
  AimCorrector,
  aimWeight,
} from '../../src/agent/aimCorrection.ts';
import { canonicalRig as rig, fkRig, pointDirection } from '../../src/rig/index.ts';
import { mulVec } from '../../src/rig/quat.ts';
import { editedReader } from './tinyAgent.ts';
import { load, loadEdited, maxDiff } from './tinyPool.ts';

describe('hand shapes', () => {
  // A made-up pointing shape: the left middle finger bent 90 degrees.
  const withShapes = (edit: (shapes: any) => void) =>
    editedReader((m) => {
      const at = (name: string) =>
        Array.from(rig.neutral.subarray(rig.index(name) * 4, rig.index(name) * 4 + 4));
      const bent = [Math.SQRT1_2, 0, 0, -Math.SQRT1_2];
      m.handShapes = {
        joints: { left: ['LeftHandMiddle1'], right: ['RightHandMiddle1'] },
        point: { left: [bent], right: [at('RightHandMiddle1')] },
        wave: { left: [at('LeftHandMiddle1')], right: [at('RightHandMiddle1')] },
      };
      edit(m.handShapes);
    });
  it('blends the behaviour’s finger pose in by progress: full mid-gesture, the stance’s at the end', async () => {
    const pool = await AgentPool.load(
      withShapes(() => {}),
      rig,
    );
    const agent = pool.agents[0];
    const j = rig.index('LeftHandMiddle1') * 4;
    agent.point({ target: [0.8, 0.5, 1.5], arm: 'left', frames: 20 });
    const seen: number[][] = [];
    while (agent.busy) {
      await pool.step();
      seen.push(Array.from(agent.pose.subarray(j, j + 4)));
    }
    expect(seen[9][0]).toBeCloseTo(Math.SQRT1_2, 6); // t/N = 0.5
    expect(seen[9][3]).toBeCloseTo(-Math.SQRT1_2, 6);
    expect(seen[19]).toEqual(Array.from(agent.stance.subarray(j, j + 4))); // t/N = 1
    expect(Math.abs(seen[2][3])).toBeLessThan(Math.SQRT1_2); // ramping up
  });
  it('refuses hand shapes that are not rotations or name unknown joints', async () => {
    await expect(
      AgentPool.load(
        withShapes((s) => (s.point.left = [[0, 0, 0, 0]])),
        rig,
      ),
    ).rejects.toThrow(/handShapes.point.left\[0\] is not a rotation/);
    await expect(
      AgentPool.load(
        withShapes((s) => (s.joints.left = ['LeftHandClaw1'])),
        rig,
      ),
    ).rejects.toThrow(/hand-shape joint 'LeftHandClaw1' is not in the rig/);
  });
});

describe('gaze', () => {
  it('turns the eyes towards the pointing target, by up to 35 degrees, and back at the end', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    const target = [0.6, 0.6, 2.5];
    const eye = rig.index('LeftEye');
    const stanceEye = Array.from(agent.stance.subarray(eye * 4, eye * 4 + 4));
    const eyeError = (pose: Float64Array) => {
      const fk = fkRig(rig, pose);
      const dir = new Float64Array(3);
      mulVec(dir, 0, fk.rotations, eye * 4, [0, 0, 1], 0);
      const to = [0, 1, 2].map((c) => target[c] - fk.positions[eye * 3 + c]);
      const cos = (dir[0] * to[0] + dir[1] * to[1] + dir[2] * to[2]) / Math.hypot(...to);
      return (Math.acos(Math.min(1, cos)) * 180) / Math.PI;
    };
    agent.point({ target, arm: 'left', frames: 20 });
    for (let t = 0; t < 10; t++) await pool.step(); // t/N = 0.5: the full weight
    const withoutGaze = Float64Array.from(agent.pose);
    withoutGaze.set(stanceEye, eye * 4);
    const turned = eyeError(withoutGaze) - eyeError(agent.pose);
    expect(turned).toBeCloseTo(Math.min(35, eyeError(withoutGaze)), 3);
    while (agent.busy) await pool.step();
    expect(Array.from(agent.pose.subarray(eye * 4, eye * 4 + 4))).toEqual(stanceEye);
  });
});

describe('aim correction', () => {
  /** The displayed left finger: its base, unit direction, and angle off the base-to-target line. */
  const finger = (pose: Float64Array, target = [0, 0, 1]) => {
    const p = fkRig(rig, pose).positions;
    const b = rig.index('LeftHandIndex1') * 3,
      t = rig.index('LeftHandIndex4') * 3;
    const f = [0, 1, 2].map((c) => p[t + c] - p[b + c]);
    const g = [0, 1, 2].map((c) => target[c] - p[b + c]);
    const n = Math.hypot(...f);
    const cos = (f[0] * g[0] + f[1] * g[1] + f[2] * g[2]) / (n * Math.hypot(...g));
    return {
      deg: (Math.acos(Math.min(1, cos)) * 180) / Math.PI,
      base: Array.from(p.slice(b, b + 3)),
      dir: f.map((v) => v / n),
    };
  };
  /** A point 1.5 m from `base`, `offDeg` off the unit direction u, turned `around` radians about it. */
  const offTarget = (base: number[], u: number[], offDeg: number, around: number) => {
    const s = Math.hypot(u[0], u[1]);
    const side = [u[1] / s, -u[0] / s, 0];
    const up = [
      u[1] * side[2] - u[2] * side[1],
      u[2] * side[0] - u[0] * side[2],
      u[0] * side[1] - u[1] * side[0],
    ];
    const off = (offDeg * Math.PI) / 180;
    return [0, 1, 2].map(
      (c) =>
        base[c] +
        1.5 *
          (Math.cos(off) * u[c] +
            Math.sin(off) * (Math.cos(around) * side[c] + Math.sin(around) * up[c])),
    );
  };
  // A pointing shape that bends the left index finger 10 degrees at each of its two inner
  // joints, so the visible finger runs well off the wrist-to-index-base line.
  const bent = [Math.cos(0.0873), 0, 0, -Math.sin(0.0873)];
  const curled = (m: any) => {
    const at = (name: string) =>
      Array.from(rig.neutral.subarray(rig.index(name) * 4, rig.index(name) * 4 + 4));
    const right = ['RightHandIndex2', 'RightHandIndex3'];
    m.handShapes = {
      joints: { left: ['LeftHandIndex2', 'LeftHandIndex3'], right },
      point: { left: [bent, bent], right: right.map(at) },
      wave: { left: ['LeftHandIndex2', 'LeftHandIndex3'].map(at), right: right.map(at) },
    };
  };
  /** The angle (degrees) of the wrist-to-index-base line off the line from the index base to the target. */
  const handLineDeg = (pose: Float64Array, target: number[]) => {
    const p = fkRig(rig, pose).positions;
    const w = rig.index('LeftHand') * 3,
      b = rig.index('LeftHandIndex1') * 3;
    const h = [0, 1, 2].map((c) => p[b + c] - p[w + c]);
    const g = [0, 1, 2].map((c) => target[c] - p[b + c]);
    const cos = (h[0] * g[0] + h[1] * g[1] + h[2] * g[2]) / (Math.hypot(...h) * Math.hypot(...g));
    return (Math.acos(Math.min(1, cos)) * 180) / Math.PI;
  };
  const pointedPose = async (target: number[], options = {}) => {
    const pool = await loadEdited(curled, options);
    pool.agents[0].point({ target, arm: 'left', frames: 20 });
    for (let t = 0; t < 10; t++) await pool.step(); // mid-gesture: the hand shape fully shown
    return Float64Array.from(pool.agents[0].pose);
  };

  it('aims the visible finger, hand shape applied, within 1 degree once fully applied', async () => {
    // The tiny agent's displayed pose, and targets in front 5 to 14 degrees off where its
    // finger points, all around it: each within the band where the correction applies fully.
    const shown = await pointedPose([0.7, 0.4, 1.6]);
    const { base, dir } = finger(shown);
    const corrector = new AimCorrector(rig);
    let checked = 0;
    for (const offDeg of [5, 9, 14])
      for (let k = 0; k < 8; k++) {
        const target = offTarget(base, dir, offDeg, (k * Math.PI) / 4);
        if (pointDirection(rig, target, 'left')[2] < -0.35) continue; // behind: not pointed at
        const pose = Float64Array.from(shown);
        expect(finger(pose, target).deg).toBeCloseTo(offDeg, 6);
        expect(corrector.apply(pose, 'left', target, 0.5)).toBe(1);
        expect(finger(pose, target).deg).toBeLessThan(1);
        expect(handLineDeg(pose, target)).toBeGreaterThan(5); // it is the finger that is aimed
        checked++;
      }
    expect(checked).toBeGreaterThan(12);
  });

  it('blends in over the reach and out over the release, never within a step', () => {
    expect(aimWeight(0, 0)).toBe(0);
    expect(aimWeight(0, 0.5)).toBe(1);
    expect(aimWeight(0, 1)).toBe(0);
    expect(aimWeight(AIM_NONE_DEG, 0.5)).toBe(0);
    // Over a 60-step gesture with the finger on its target, no step moves the weight by more
    // than a sixth of its range.
    let most = 0;
    for (let t = 1; t <= 60; t++)
      most = Math.max(most, Math.abs(aimWeight(0, t / 60) - aimWeight(0, (t - 1) / 60)));
    expect(most).toBeLessThan(1 / 6);
  });

  it('shown over steps, eases onto the aim no faster than its rate limit, then stays on it', async () => {
    // The pose held still from the first step, 12 degrees off: the frame's correction is full at
    // once, the shown one creeps to it at AIM_CREEP_M of fingertip travel a step.
    const shown = await pointedPose([0.7, 0.4, 1.6]);
    const { base, dir } = finger(shown);
    const target = offTarget(base, dir, 12, 1);
    const corrector = new AimCorrector(rig);
    const tip = (pose: Float64Array) => {
      const p = fkRig(rig, pose).positions,
        t = rig.index('LeftHandIndex4') * 3;
      return [p[t], p[t + 1], p[t + 2]];
    };
    const still = tip(shown);
    const tips: number[][] = [];
    let last = Infinity;
    for (let t = 0; t < 40; t++) {
      const pose = Float64Array.from(shown);
      corrector.follow(pose, 'left', target, 0.5, 3);
      tips.push(tip(pose));
      last = finger(pose, target).deg;
    }
    const steps = tips.slice(1).map((p, k) => Math.hypot(...p.map((v, c) => v - tips[k][c])));
    // The first step only sees the fingertip (no step of the models' yet): no correction.
    expect(Math.hypot(...tips[0].map((v, c) => v - still[c]))).toBeLessThan(1e-9);
    expect(Math.max(...steps)).toBeLessThan(AIM_CREEP_M * 1.05);
    expect(Math.max(...steps)).toBeGreaterThan(AIM_CREEP_M * 0.5);
    expect(last).toBeLessThan(0.5);
    // A gesture that ends (no target) eases the correction out the same way.
    const out: number[][] = [];
    for (let t = 0; t < 40; t++) {
      const pose = Float64Array.from(shown);
      corrector.follow(pose, null, null, 1, 3);
      out.push(tip(pose));
    }
    const back = out.map((p, k) =>
      Math.hypot(...p.map((v, c) => v - (k ? out[k - 1] : tips[39])[c])),
    );
    expect(Math.max(...back)).toBeLessThan(AIM_CREEP_M * 1.05);
    expect(Math.hypot(...out[39].map((v, c) => v - still[c]))).toBeLessThan(1e-6);
  });

  it("each agent of a pool keeps its own correction: a point corrected beside it leaves another's arm alone", async () => {
    const first = finger(await pointedPose([0.7, 0.4, 1.6]));
    const target = offTarget(first.base, first.dir, 8, 1);
    const together = await loadEdited(curled, { aimCorrection: true, size: 2 });
    const alone = await loadEdited(curled, { aimCorrection: true, size: 2 });
    together.agents[0].point({ target, arm: 'left', frames: 20 });
    together.agents[1].point({ target: [0.6, 0.5, 1.5], arm: 'left', frames: 20 });
    alone.agents[1].point({ target: [0.6, 0.5, 1.5], arm: 'left', frames: 20 });
    let aimed = 0;
    for (let t = 0; t < 20; t++) {
      await together.step();
      await alone.step();
      expect(maxDiff(together.agents[1].pose, alone.agents[1].pose)).toBeLessThan(1e-9);
      aimed = Math.max(aimed, maxDiff(together.agents[0].pose, together.agents[1].pose));
    }
    expect(aimed).toBeGreaterThan(0.01); // the first agent was pointing elsewhere, corrected
  });

  it('the pool shows the corrected finger', async () => {
    // A target 8 degrees off where the tiny agent's finger points: near enough to correct fully.
    const first = finger(await pointedPose([0.7, 0.4, 1.6]));
    const target = offTarget(first.base, first.dir, 8, 1);
    const plain = await pointedPose(target);
    const aimed = await pointedPose(target, { aimCorrection: true });
    expect(finger(plain, target).deg).toBeLessThan(15);
    expect(finger(aimed, target).deg).toBeLessThan(1);
    const expected = Float64Array.from(plain);
    expect(new AimCorrector(rig).apply(expected, 'left', target, 0.5)).toBe(1);
    expect(maxDiff(aimed, expected)).toBeLessThan(1e-9);
  });
});
