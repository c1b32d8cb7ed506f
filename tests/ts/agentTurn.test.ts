/**
 * Turning before a point: a target far round is turned to first, as a real standing turn steps
 * (public/models/turns.json), the upper body leading and the arm rising over the turn's end, on
 * the pool's fixed steps; a click during a turn blends on from the pose and rate it finds; a
 * target on the floor at the feet is pointed down at. On the tiny fixture agent and, for the
 * finger and the bones' steps, on the shipped agent.
 */
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { AgentPool, type GestureAgent, type GestureEnd } from '../../src/agent/index.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { TURN_LEAD_S, TURN_MAX_LEAD_DEG } from '../../src/agent/turnMotion.ts';
import {
  TURN_THRESHOLD_DEG,
  angleDiff,
  fromHeadingFrame,
  toHeadingFrame,
} from '../../src/agent/turning.ts';
import { fingerErrorDeg } from '../../src/metrics/index.ts';
import { canonicalRig as rig, fkRig, type Gesture } from '../../src/rig/index.ts';
import { angleBetween, mulVec } from '../../src/rig/quat.ts';
import { repoRoot } from '../support/helpers.ts';
import { load } from './tinyPool.ts';

type PointGesture = Extract<Gesture, { type: 'point' }>;
const deg = (r: number) => (r * 180) / Math.PI;
/** Embedder frame: behind the character and to its left, 2 m off. */
const BEHIND = [0.6, 0.3, -2];
const facing = (target: number[]) => Math.atan2(target[0], target[2]);

async function runToEnd(pool: AgentPool, agent: GestureAgent) {
  const headings = [agent.heading];
  while (agent.busy) {
    await pool.step();
    headings.push(agent.heading);
  }
  return headings;
}

describe('turning before a point (tiny agent)', () => {
  it('turns to face a target behind, eased from rest and back to it, the point overlapping its end', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    const ends: GestureEnd[] = [];
    agent.onEnd((e) => ends.push(e));
    const g = agent.point({ target: BEHIND, frames: 20, turn: true }) as PointGesture;
    expect(g.arm).toBe('left'); // the side it turns to
    const turnFrames = agent.active!.turnFrames;
    expect(turnFrames).toBeGreaterThan(0);
    const posed = Float64Array.from(agent.pose);
    const headings = [agent.heading];
    const progress: number[] = [];
    while (agent.busy) {
      await pool.step();
      headings.push(agent.heading);
      progress.push(agent.active?.t ?? 20);
    }
    const steps = headings.slice(1).map((h, k) => h - headings[k]);
    const fastest = deg(Math.max(...steps.map(Math.abs)));
    const rateJump = deg(Math.max(...steps.slice(1).map((s, k) => Math.abs(s - steps[k]))));
    console.log(
      `turn of ${deg(facing(BEHIND)).toFixed(1)} deg in ${ends[0].turnFrames} steps; ` +
        `fastest step ${fastest.toFixed(2)} deg, largest change of rate ${rateJump.toFixed(2)} deg/step`,
    );
    // Eased from rest and back: the first and last steps of the turn are slow, and the rate
    // changes by far less than the fastest step from one step to the next.
    expect(deg(Math.abs(steps[0]))).toBeLessThan(0.1);
    expect(deg(Math.abs(steps[turnFrames - 1]))).toBeLessThan(fastest / 4);
    expect(rateJump).toBeLessThan(fastest / 3);
    expect(Math.abs(deg(angleDiff(agent.heading, facing(BEHIND))))).toBeLessThan(1e-9);
    // The turn is part of the point: one end event, its frames the point's own, the models
    // starting over the turn's last steps.
    expect(ends).toHaveLength(1);
    expect(ends[0]).toMatchObject({ frames: 20, interrupted: false, turnFrames });
    const overlap = turnFrames + 20 - (headings.length - 1);
    expect(overlap).toBeGreaterThan(0);
    expect(progress[turnFrames - 1]).toBe(overlap); // stepping the point before the turn ends
    // The point is at the target in the turned frame.
    expect(Array.from(g.target)).toEqual(toHeadingFrame(BEHIND, agent.heading));
    expect(g.target[0]).toBeCloseTo(0, 9);
    expect(g.target[2]).toBeGreaterThan(2);
    expect(posed.length).toBe(agent.pose.length);
  });

  it('does not turn for a target within the threshold, nor where turn is false', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    const a = (TURN_THRESHOLD_DEG - 5) * (Math.PI / 180);
    agent.point({ target: [2 * Math.sin(a), 0.3, 2 * Math.cos(a)], turn: true });
    expect(agent.active!.turnFrames).toBe(0);
    const b = (TURN_THRESHOLD_DEG + 20) * (Math.PI / 180);
    agent.point({ target: [2 * Math.sin(b), 0.3, 2 * Math.cos(b)] });
    expect(agent.active!.turnFrames).toBe(0);
    agent.point({ target: [2 * Math.sin(b), 0.3, 2 * Math.cos(b)], turn: true });
    expect(agent.active!.turnFrames).toBeGreaterThan(0);
  });

  it.each([
    ['behind, turn: false', { target: BEHIND }, /^point: the target is behind the character/],
    ['behind, default', { target: [0, 0.5, -2] }, /behind the character/],
    [
      'in its own torso, turn: true',
      { target: [0, 0.2, -0.1], turn: true },
      /on the character's own torso/,
    ],
    ['in its own head, turn: true', { target: [0, 0.7, 0.02], turn: true }, /own head/],
    ['at the shoulder', { target: [0.2066, 0.469, 0], arm: 'left' as const }, /at the shoulder/],
  ])('refuses a target %s', async (_n, options, message) => {
    const pool = await load();
    expect(() => pool.agents[0].point(options)).toThrow(message);
    expect(pool.agents[0].busy).toBe(false);
    expect(pool.agents[0].heading).toBe(0);
  });

  it('turns the same whatever the display rate', async () => {
    const after = async (hz: number, seconds: number) => {
      const pool = await load();
      const agent = pool.agents[0];
      agent.point({ target: BEHIND, frames: 20, turn: true });
      for (let k = 0; k < Math.round(seconds * hz); k++) await pool.update(1 / hz);
      return [agent.heading, agent.displayHeading];
    };
    const [h10, d10] = await after(10, 1);
    const [h144, d144] = await after(144, 1);
    console.log(
      `heading after 1 s: ${deg(h10).toFixed(3)} at 10 Hz, ${deg(h144).toFixed(3)} at 144 Hz`,
    );
    expect(h10).toBeGreaterThan(0.5);
    expect(h10).toBeLessThan(facing(BEHIND));
    expect(Math.abs(h10 - h144)).toBeLessThan(1e-9);
    expect(Math.abs(d10 - d144)).toBeLessThan(0.01);
    // Between steps the display heading lies between the last two steps' headings.
    const pool = await load();
    const agent = pool.agents[0];
    agent.point({ target: BEHIND, frames: 20, turn: true });
    for (let k = 0; k < 20; k++) await pool.step();
    const before = agent.heading;
    await pool.update(0.5 / rig.fps);
    expect(agent.heading).toBe(before);
    await pool.update(0.6 / rig.fps);
    const next = agent.heading;
    await pool.update(0.2 / rig.fps);
    expect(agent.displayHeading).toBeGreaterThan(before);
    expect(agent.displayHeading).toBeLessThan(next);
  });

  it('a gesture that interrupts a turn settles the heading where it got to; a point turns on from there', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    const ends: GestureEnd[] = [];
    agent.onEnd((e) => ends.push(e));
    agent.point({ target: BEHIND, frames: 20, turn: true });
    for (let k = 0; k < 25; k++) await pool.step();
    const mid = agent.heading;
    expect(mid).toBeGreaterThan(0.2);
    agent.wave({ arm: 'right', exaggeration: 0.5, frames: 12 });
    expect(ends[0]).toMatchObject({ frames: 0, turnFrames: 25, interrupted: true });
    // The turn's rate dies away (no stop in one step), and the character comes to rest where
    // the turn had got to.
    const before = agent.heading;
    await pool.step();
    expect(agent.heading - before).toBeGreaterThan(0);
    await runToEnd(pool, agent);
    expect(agent.heading).toBeCloseTo(mid, 12);
    // A point at something ahead of where it now faces turns no more; one far round does.
    const ahead = Array.from(fromHeadingFrame([0.2, 0.3, 2], mid));
    expect(toHeadingFrame(ahead, mid).map((v, k) => v - [0.2, 0.3, 2][k])).toEqual(
      [0, 0, 0].map(() => expect.closeTo(0, 12)),
    );
    agent.point({ target: ahead, turn: true });
    expect(agent.active!.turnFrames).toBe(0);
    agent.point({ target: [-2, 0.3, 0.1], turn: true });
    await runToEnd(pool, agent);
    expect(deg(angleDiff(agent.heading, facing([-2, 0.3, 0.1])))).toBeCloseTo(0, 6);
    // A queued point is resolved against the heading the gestures before it leave.
    agent.point({ target: BEHIND, frames: 10, turn: true });
    const queued = agent.point({ target: BEHIND, frames: 10 }, true) as PointGesture;
    expect(queued.target[0]).toBeCloseTo(0, 9);
    agent.stop();
    expect(agent.busy).toBe(false);
    for (let k = 0; k < 3; k++) await pool.step();
    expect(agent.heading).toBe(agent.displayHeading);
  });
});

describe('turning before a point (shipped agent, aim correction)', () => {
  it('ends facing the target with the visible finger on it at the hold', async () => {
    const pool = await AgentPool.load(directoryReader(join(repoRoot, 'public/models')), rig, {
      aimCorrection: true,
    });
    const agent = pool.agents[0];
    const order = Array.from(rig.descriptionJoints);
    const tipJoints = [rig.index('LeftHandIndex4'), rig.index('RightHandIndex4')];
    const results: string[] = [];
    for (const target of [BEHIND, [-1.5, 1.2, -1], [2.5, -0.6, 0.4]]) {
      const frames: number[][] = [];
      const tips: number[][] = [];
      const off = pool.onStep(() => {
        // The embedder's frame: the root frame turned by the heading.
        const p = fkRig(rig, agent.pose).positions;
        const at = (j: number) =>
          toHeadingFrame([p[j * 3], p[j * 3 + 1], p[j * 3 + 2]], -agent.heading);
        frames.push(order.flatMap(at));
        tips.push(tipJoints.flatMap(at));
      });
      const g = agent.point({ target, turn: true });
      await runToEnd(pool, agent);
      off();
      const headingErr = Math.abs(deg(angleDiff(agent.heading, facing(target))));
      const finger = fingerErrorDeg(
        { frames: frames.length, data: Float64Array.from(frames.flat()) },
        { frames: tips.length, data: Float64Array.from(tips.flat()) },
        target,
        g.arm,
      );
      results.push(
        `${target.join(',')}: heading ${headingErr.toFixed(3)} deg, finger ${finger.toFixed(2)} deg`,
      );
      expect(headingErr).toBeLessThan(1);
      expect(finger).toBeLessThanOrEqual(1); // measured 0.02 degrees at most; 5.6 to 8.8 uncorrected
    }
    console.log(results.join('\n'));
  }, 60_000);
});

/** A joint's facing about the vertical (radians): its +Z in the root frame, as a heading. */
function jointYaw(rotations: Float64Array, joint: number): number {
  const f = new Float64Array(3);
  mulVec(f, 0, rotations, joint * 4, [0, 0, 1], 0);
  return Math.atan2(f[0], f[2]);
}

/** The character's joints in the embedder's frame (the root frame turned by the heading). */
function worldJoints(agent: GestureAgent): Float64Array {
  return fromHeadingFrame(fkRig(rig, agent.pose).positions, agent.heading);
}

describe('a turn as a person turns (tiny agent)', () => {
  /** 90 degrees to the left: the character's left is +X. */
  const LEFT = [2, 0.3, 0.05];

  it('steps: the knees bend and the feet move against the body while it turns', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    agent.point({ target: LEFT, turn: true });
    const frames = agent.active!.turnFrames;
    const stance = Float64Array.from(agent.stance);
    const rest = fkRig(rig, stance).positions.slice();
    const feet = ['LeftFoot', 'RightFoot'].map((n) => rig.index(n));
    const knees = ['LeftLeg', 'RightLeg'].map((n) => rig.index(n));
    let knee = 0,
      foot = 0,
      legWeight = 0;
    for (let k = 0; k < frames; k++) {
      await pool.step();
      const p = fkRig(rig, agent.pose).positions;
      for (const j of knees)
        knee = Math.max(knee, deg(angleBetween(stance, j * 4, agent.pose, j * 4)));
      for (const j of feet)
        foot = Math.max(
          foot,
          Math.hypot(
            p[j * 3] - rest[j * 3],
            p[j * 3 + 1] - rest[j * 3 + 1],
            p[j * 3 + 2] - rest[j * 3 + 2],
          ),
        );
      legWeight = Math.max(legWeight, agent.legWeight);
    }
    console.log(
      `90-degree turn in ${frames} steps: knee bent up to ${knee.toFixed(1)} deg, a foot moved ${(100 * foot).toFixed(1)} cm against the hips`,
    );
    expect(knee).toBeGreaterThan(10);
    expect(foot).toBeGreaterThan(0.05); // the clip's own steps: a pivot and a short step
    expect(legWeight).toBe(1);
    // Turned, the legs are back in the stance.
    await runToEnd(pool, agent);
    for (const j of knees)
      expect(deg(angleBetween(stance, j * 4, agent.pose, j * 4))).toBeLessThan(0.01);
    expect(agent.legWeight).toBe(0);
  });

  it('the torso and head twist toward the target before the hips and feet move', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    agent.point({ target: LEFT, turn: true });
    const lead = Math.round(TURN_LEAD_S * rig.fps);
    for (let k = 0; k < lead; k++) await pool.step();
    const r = fkRig(rig, agent.pose).rotations;
    const spine = deg(jointYaw(r, rig.index('Spine2')));
    const head = deg(jointYaw(r, rig.index('Head')));
    const foot = deg(jointYaw(r, rig.index('LeftFoot')));
    console.log(
      `after ${TURN_LEAD_S} s of a 90-degree turn: hips ${deg(agent.heading).toFixed(2)} deg, ` +
        `chest ${spine.toFixed(1)} deg and head ${head.toFixed(1)} deg ahead of them`,
    );
    expect(deg(agent.heading)).toBeLessThan(1); // the hips have hardly moved
    expect(Math.abs(foot)).toBeLessThan(2); // nor the feet
    expect(spine).toBeGreaterThan(15);
    expect(head).toBeGreaterThan(30);
    expect(head).toBeLessThanOrEqual(TURN_MAX_LEAD_DEG + 5);
  });

  it('a target on the floor at the feet is pointed at as it is, turning or not', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    const floor = -rig.rootHeight;
    for (const target of [
      [0.1, floor, 0.25],
      [-0.05, floor, 0.1],
      [0.15, floor, -0.05],
    ]) {
      const g = agent.point({ target, turn: true }) as PointGesture;
      expect(agent.active!.turnFrames).toBe(0);
      expect(Array.from(g.target)).toEqual(target);
    }
  });
});

/** Five clicks 0.3 s apart, three of them behind or far to the side of where it then faces. */
const CLICKS = [
  [0.6, 0.3, -2],
  [-1.5, 0.5, -1.5],
  [2, 0.5, 0.3],
  [0.3, 1.0, 2],
  [-2, 0.2, 0.2],
];

describe('clicks during turns (shipped agent)', () => {
  it('blend on from the pose and the rate they find: no bone steps over 0.15 m, the arm is never frozen', async () => {
    const pool = await AgentPool.load(directoryReader(join(repoRoot, 'public/models')), rig);
    const agent = pool.agents[0];
    let previous = worldJoints(agent);
    let worst = 0,
      where = '',
      step = 0,
      frozen = 0;
    const rates: number[] = [];
    let heading = agent.heading;
    const record = () => {
      const now = worldJoints(agent);
      let moved = 0;
      for (let j = 0; j < now.length; j += 3) {
        const d = Math.hypot(
          now[j] - previous[j],
          now[j + 1] - previous[j + 1],
          now[j + 2] - previous[j + 2],
        );
        moved = Math.max(moved, d);
        if (d > worst) [worst, where] = [d, `${rig.joints[j / 3]} at step ${step}`];
      }
      if (agent.busy && moved < 1e-4) frozen += 1;
      rates.push(deg(agent.heading - heading));
      heading = agent.heading;
      previous = now;
    };
    const gap = Math.round(0.3 * rig.fps);
    for (const target of CLICKS) {
      agent.point({ target, turn: true });
      for (let k = 0; k < gap; k++, step++) {
        await pool.step();
        record();
      }
    }
    while (agent.busy) {
      await pool.step();
      step++;
      record();
    }
    const rateJump = Math.max(...rates.slice(1).map((r, k) => Math.abs(r - rates[k])));
    console.log(
      `5 clicks 0.3 s apart: largest step of a bone ${worst.toFixed(3)} m (${where}); ` +
        `largest change of the turn's rate ${rateJump.toFixed(2)} deg/step; ${frozen} still steps while busy`,
    );
    expect(worst).toBeLessThanOrEqual(0.15);
    expect(rateJump).toBeLessThan(2.5);
    expect(frozen).toBe(0);
    expect(Math.abs(deg(angleDiff(agent.heading, facing(CLICKS[4]))))).toBeLessThan(1e-6);
  }, 60_000);
});

describe('a point at the floor by the feet (shipped agent, aim correction)', () => {
  it('points down at it', async () => {
    const pool = await AgentPool.load(directoryReader(join(repoRoot, 'public/models')), rig, {
      aimCorrection: true,
    });
    const agent = pool.agents[0];
    const target = [0.1, -rig.rootHeight, 0.3];
    const order = Array.from(rig.descriptionJoints);
    const frames: number[][] = [];
    const tips: number[][] = [];
    let lowest = 1;
    const g = agent.point({ target, turn: true }) as PointGesture;
    const tip = rig.index(g.arm === 'left' ? 'LeftHandIndex4' : 'RightHandIndex4');
    const base = rig.index(g.arm === 'left' ? 'LeftHandIndex1' : 'RightHandIndex1');
    const off = pool.onStep(() => {
      const p = fkRig(rig, agent.pose).positions;
      frames.push(order.flatMap((j) => [p[j * 3], p[j * 3 + 1], p[j * 3 + 2]]));
      tips.push([tip, tip].flatMap((j) => [p[j * 3], p[j * 3 + 1], p[j * 3 + 2]]));
      const d = [0, 1, 2].map((c) => p[tip * 3 + c] - p[base * 3 + c]);
      lowest = Math.min(lowest, d[1] / Math.hypot(...d));
    });
    while (agent.busy) await pool.step();
    off();
    const finger = fingerErrorDeg(
      { frames: frames.length, data: Float64Array.from(frames.flat()) },
      { frames: tips.length, data: Float64Array.from(tips.flat()) },
      target,
      g.arm,
    );
    console.log(
      `floor target ${target.join(',')}: finger ${finger.toFixed(2)} deg off at the hold, pointing ${deg(-Math.asin(lowest)).toFixed(0)} deg below level at its lowest`,
    );
    expect(agent.heading).toBe(0);
    expect(lowest).toBeLessThan(-0.7); // more than 45 degrees down
    // Below the models' trained range (-60 degrees of elevation from the shoulder) the finger
    // misses the spot by far more than within it (48 degrees measured), while pointing down.
    expect(finger).toBeLessThan(55);
  }, 60_000);
});
