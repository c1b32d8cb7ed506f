/**
 * Turning before a point: a target far round is turned to first, at the documented rate, eased,
 * on the pool's fixed steps; then pointed at from the new facing. On the tiny fixture agent and,
 * for where the finger ends, on the shipped agent with aim correction.
 */
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { AgentPool, type GestureAgent, type GestureEnd } from '../../src/agent/index.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import {
  TURN_RATE_DEG_S,
  TURN_THRESHOLD_DEG,
  angleDiff,
  toHeadingFrame,
} from '../../src/agent/turning.ts';
import { fingerErrorDeg } from '../../src/metrics/index.ts';
import { canonicalRig as rig, fkRig, type Gesture } from '../../src/rig/index.ts';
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
  it('turns to face a target behind, eased and never faster than the rate, then points', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    const ends: GestureEnd[] = [];
    agent.onEnd((e) => ends.push(e));
    const g = agent.point({ target: BEHIND, frames: 20, turn: true }) as PointGesture;
    expect(g.arm).toBe('left'); // the side it turns to
    expect(agent.active!.turnFrames).toBeGreaterThan(0);
    const posed = Float64Array.from(agent.pose);
    const headings = await runToEnd(pool, agent);
    const steps = headings.slice(1).map((h, k) => Math.abs(h - headings[k]));
    const perStep = TURN_RATE_DEG_S / rig.fps;
    const fastest = deg(Math.max(...steps));
    console.log(
      `turn of ${deg(facing(BEHIND)).toFixed(1)} deg in ${ends[0].turnFrames} steps; fastest step ${fastest.toFixed(3)} deg (limit ${perStep})`,
    );
    expect(fastest).toBeLessThanOrEqual(perStep + 1e-9);
    expect(fastest).toBeGreaterThan(perStep * 0.99); // a long turn reaches the rate
    // Eased: the first and last steps of the turn are much slower than the rate.
    expect(deg(steps[0])).toBeLessThan(perStep / 4);
    expect(deg(steps[ends[0].turnFrames - 1])).toBeLessThan(perStep / 4);
    expect(Math.abs(deg(angleDiff(agent.heading, facing(BEHIND))))).toBeLessThan(1e-9);
    // The turn is part of the point: one end event, its frames the point's own.
    expect(ends).toHaveLength(1);
    expect(ends[0]).toMatchObject({ frames: 20, interrupted: false });
    expect(ends[0].turnFrames).toBe(headings.length - 1 - 20);
    // The pose held while turning; the point is at the target in the turned frame.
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
      'on its own body, turn: true',
      { target: [0, 0.2, -0.1], turn: true },
      /on the character's own body/,
    ],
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

  it('a gesture that interrupts a turn leaves the heading where it got to; a point turns on from there', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    const ends: GestureEnd[] = [];
    agent.onEnd((e) => ends.push(e));
    agent.point({ target: BEHIND, frames: 20, turn: true });
    for (let k = 0; k < 15; k++) await pool.step();
    const mid = agent.heading;
    expect(mid).toBeGreaterThan(0.2);
    agent.wave({ arm: 'right', exaggeration: 0.5, frames: 10 });
    expect(ends[0]).toMatchObject({ frames: 0, turnFrames: 15, interrupted: true });
    await runToEnd(pool, agent);
    expect(agent.heading).toBe(mid);
    // A point at something ahead of where it now faces turns no more; one far round does.
    agent.point({ target: toHeadingFrameInverse([0.2, 0.3, 2], mid), turn: true });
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

/** The embedder-frame point that is `p` in the root frame at `heading`. */
function toHeadingFrameInverse(p: number[], heading: number): number[] {
  return toHeadingFrame(p, -heading);
}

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
