/**
 * Holding and following, on the shipped agent: a point holds for its `hold` (or until
 * release()) at its hold phase, with the models still stepped; it follows a moving target (a
 * function or an Object3D) with the finger on it, the head turned toward it within its limits;
 * bad holds and targets that fail are refused or end the hold, naming the problem.
 */
import { join } from 'node:path';
import { Group, Object3D } from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import { AgentPool, type GestureAgent, type GestureEnd } from '../../src/agent/index.ts';
import { HEAD_PITCH_LIMIT_DEG, HEAD_YAW_LIMIT_DEG, headFacing } from '../../src/agent/headTurn.ts';
import { HOLD_PHASE, MAX_HOLD_S } from '../../src/agent/hold.ts';
import { RELEASE_FADE_S } from '../../src/agent/holdPose.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { canonicalRig as rig, fkRig, type Gesture } from '../../src/rig/index.ts';
import { repoRoot } from '../support/helpers.ts';

type PointGesture = Extract<Gesture, { type: 'point' }>;
const deg = (r: number) => (r * 180) / Math.PI;
const models = directoryReader(join(repoRoot, 'public/models'));

/** The canonical rig's visible finger (HandIndex1 -> HandIndex4) off the line from its base to `target`, degrees. */
function fingerDeg(pose: Float64Array, arm: 'left' | 'right', target: ArrayLike<number>): number {
  const p = fkRig(rig, pose).positions;
  const side = arm === 'left' ? 'Left' : 'Right';
  const b = rig.index(`${side}HandIndex1`) * 3,
    t = rig.index(`${side}HandIndex4`) * 3;
  const f = [0, 1, 2].map((c) => p[t + c] - p[b + c]);
  const g = [0, 1, 2].map((c) => target[c] - p[b + c]);
  const cos = (f[0] * g[0] + f[1] * g[1] + f[2] * g[2]) / (Math.hypot(...f) * Math.hypot(...g));
  return deg(Math.acos(Math.min(1, Math.max(-1, cos))));
}

function tipOf(pose: Float64Array, arm: 'left' | 'right'): number[] {
  const p = fkRig(rig, pose).positions;
  const j = rig.index(arm === 'left' ? 'LeftHandIndex4' : 'RightHandIndex4') * 3;
  return [p[j], p[j + 1], p[j + 2]];
}

interface Step {
  t: number;
  held: number;
  /** Whether this step was one of the hold's. */
  holding: boolean;
  pose: Float64Array;
  target: number[];
}

/** Steps until the agent is idle (or `limit` steps), recording each step of its point. */
async function record(pool: AgentPool, agent: GestureAgent, limit = 2000): Promise<Step[]> {
  const steps: Step[] = [];
  for (let k = 0; k < limit && agent.busy; k++) {
    // The gesture's own record, still there once it ends.
    const a = agent.active!;
    const held = a.held;
    await pool.step();
    if (a.gesture.type !== 'point') continue;
    steps.push({
      t: a.t,
      held: a.held,
      holding: a.held > held,
      pose: Float64Array.from(agent.pose),
      target: Array.from(a.gesture.target),
    });
  }
  return steps;
}

describe('holding a point (shipped agent)', () => {
  let pool: AgentPool;
  let agent: GestureAgent;
  const ends: GestureEnd[] = [];
  beforeAll(async () => {
    pool = await AgentPool.load(models, rig, { aimCorrection: true });
    agent = pool.agents[0];
    agent.onEnd((e) => ends.push(e));
  });
  const target = [-0.7, 0.5, 1.8];

  it('holds for its hold at the hold phase, steady but not frozen, then runs the rest of the gesture', async () => {
    const frames = pool.defaultFrames.point;
    const startPose = pool.restPose;
    agent.point({ target, startPose });
    const plain = await record(pool, agent);
    ends.length = 0;
    agent.point({ target, startPose, hold: 1.5 });
    const held = await record(pool, agent);
    const holdAt = Math.round(HOLD_PHASE * frames);
    expect(plain).toHaveLength(frames);
    expect(held).toHaveLength(frames + 45);
    expect(ends).toEqual([expect.objectContaining({ frames: frames + 45, heldFrames: 45 })]);
    expect(ends[0]).toMatchObject({ interrupted: false, error: null });
    const holding = held.filter((s) => s.holding);
    expect(holding).toHaveLength(45);
    expect(holding.every((s) => s.t === holdAt)).toBe(true);
    // The same gesture up to its hold, and after it: the models paused while it held.
    for (let k = 0; k < holdAt; k++) expect(held[k].pose).toEqual(plain[k].pose);
    for (let k = holdAt; k < frames; k++) expect(held[k + 45].pose).toEqual(plain[k].pose);
    // Steady with the models' own slight life: the fingertip moves, by millimetres.
    const start = tipOf(held[holdAt].pose, 'right');
    const drift = Math.max(
      ...holding.map((s) => Math.hypot(...tipOf(s.pose, 'right').map((v, c) => v - start[c]))),
    );
    const worst = Math.max(...holding.map((s) => fingerDeg(s.pose, 'right', target)));
    console.log(
      `hold of 45 steps at t=${holdAt}/${frames}: tip drift ${(drift * 1000).toFixed(2)} mm, ` +
        `finger at most ${worst.toFixed(3)} deg`,
    );
    expect(drift).toBeGreaterThan(1e-5);
    expect(drift).toBeLessThan(0.03);
    expect(worst).toBeLessThanOrEqual(1);
  });

  it("holds 'until-release' until release(), then ends as a timed hold does", async () => {
    ends.length = 0;
    agent.point({ target, hold: 'until-release' });
    for (let k = 0; k < 300; k++) await pool.step();
    expect(agent.busy).toBe(true);
    const holdAt = agent.active!.holdAt;
    expect(agent.active).toMatchObject({ t: holdAt, held: 300 - holdAt });
    agent.release();
    const rest = await record(pool, agent);
    expect(rest).toHaveLength(pool.defaultFrames.point - holdAt);
    expect(ends).toEqual([
      expect.objectContaining({ heldFrames: 300 - holdAt, interrupted: false, error: null }),
    ]);
    // A release before the hold: no hold at all.
    agent.point({ target, hold: 'until-release' });
    await pool.step();
    agent.release();
    expect(await record(pool, agent)).toHaveLength(pool.defaultFrames.point - 1);
    expect(ends.at(-1)!.heldFrames).toBe(0);
    agent.release(); // nothing to release: nothing happens
    expect(agent.busy).toBe(false);
  });

  it('is interrupted by a new gesture as any gesture is, and a queued one waits for its release', async () => {
    ends.length = 0;
    agent.point({ target, hold: 'until-release' });
    for (let k = 0; k < 60; k++) await pool.step();
    const holdAt = agent.active!.holdAt;
    agent.wave({ arm: 'left', exaggeration: 0.5 }, true);
    for (let k = 0; k < 30; k++) await pool.step();
    expect(agent.active!.gesture.type).toBe('point'); // the wave waits
    agent.point({ target: [0.6, 0.4, 1.8] });
    expect(ends).toEqual([
      expect.objectContaining({ interrupted: true, heldFrames: 90 - holdAt, frames: 90 }),
    ]);
    // The new point runs whole, then the queued wave.
    expect(await record(pool, agent)).toHaveLength(pool.defaultFrames.point);
    expect(ends.map((e) => e.gesture.type)).toEqual(['point', 'point', 'wave']);
    expect(ends[1]).toMatchObject({ interrupted: false, heldFrames: 0 });
  });

  it.each([-1, -0.01, NaN, Infinity, MAX_HOLD_S + 0.5, '2', 'forever', null])(
    'refuses a hold of %s, naming hold',
    (hold) => {
      expect(() => agent.point({ target, hold: hold as never })).toThrow(
        /^point: hold must be seconds from 0 to 600 or 'until-release', not /,
      );
      expect(agent.busy).toBe(false);
    },
  );

  it('takes holds of 0 and of MAX_HOLD_S', () => {
    agent.point({ target, hold: 0 });
    expect(agent.active!.hold).toBe(0);
    agent.point({ target, hold: MAX_HOLD_S });
    expect(agent.active!.hold).toBe(MAX_HOLD_S * rig.fps);
    agent.stop();
  });
});

describe('following a moving target (shipped agent, aim correction)', () => {
  let pool: AgentPool;
  let agent: GestureAgent;
  const ends: GestureEnd[] = [];
  beforeAll(async () => {
    pool = await AgentPool.load(models, rig, { aimCorrection: true });
    agent = pool.agents[0];
    agent.onEnd((e) => ends.push(e));
  });

  it('keeps the finger within 2 degrees of a target crossing the front at 1 m/s, the head within its limits', async () => {
    // 1.8 m ahead at chest height, from the character's left across to its right at 1 m/s
    // (read once a step), pointed at with the right arm.
    let reads = 0;
    const speed = 1 / rig.fps;
    const at = (k: number) => [0.6 - speed * k, 0.45, 1.8];
    const moving = () => at(reads++);
    ends.length = 0;
    agent.point({ target: moving, arm: 'right', hold: 1.5, startPose: pool.restPose });
    const steps = await record(pool, agent);
    const holding = steps.filter((s) => s.holding);
    expect(holding).toHaveLength(45);
    // The target each step is the one read at that step: it moved 1 m/s all through the hold.
    for (let k = 1; k < holding.length; k++)
      expect(holding[k - 1].target[0] - holding[k].target[0]).toBeCloseTo(speed, 12);
    const errors = holding.map((s) => fingerDeg(s.pose, 'right', s.target));
    const facing = steps.map((s) => headFacing(rig, fkRig(rig, s.pose)));
    const yaw = facing.map((f) => deg(f.yaw));
    const pitch = facing.map((f) => deg(f.pitch));
    console.log(
      `following at 1 m/s from x=${holding[0].target[0].toFixed(2)} to ${holding.at(-1)!.target[0].toFixed(2)}: ` +
        `finger at most ${Math.max(...errors).toFixed(3)} deg over ${holding.length} held steps; ` +
        `head yaw ${Math.min(...yaw).toFixed(1)} to ${Math.max(...yaw).toFixed(1)} deg, pitch ${Math.min(...pitch).toFixed(1)} to ${Math.max(...pitch).toFixed(1)}`,
    );
    expect(Math.max(...errors)).toBeLessThanOrEqual(2);
    expect(Math.max(...yaw.map(Math.abs))).toBeLessThanOrEqual(HEAD_YAW_LIMIT_DEG + 0.5);
    expect(Math.max(...pitch.map(Math.abs))).toBeLessThanOrEqual(HEAD_PITCH_LIMIT_DEG + 0.5);
    // The head follows the target: it faces it (within a few degrees) through the hold.
    const eyes = (s: Step) => {
      const p = fkRig(rig, s.pose).positions;
      const l = rig.index('LeftEye') * 3,
        r = rig.index('RightEye') * 3;
      return [0, 1, 2].map((c) => (p[l + c] + p[r + c]) / 2);
    };
    holding.forEach((s, k) => {
      const e = eyes(s);
      const want = deg(Math.atan2(s.target[0] - e[0], s.target[2] - e[2]));
      expect(Math.abs(yaw[steps.indexOf(s)] - want), `held step ${k}`).toBeLessThan(3);
    });
    // No snap where the hold hands the moved arm back to the models: over the hold and the
    // release's first RELEASE_FADE_S, the fingertip moves at most 4 cm a step (1.2 m/s).
    const last = steps.indexOf(holding.at(-1)!);
    const window = steps.slice(steps.indexOf(holding[0]), last + 1 + RELEASE_FADE_S * rig.fps);
    const tipSteps = window.slice(1).map((s, k) => {
      const [a, b] = [tipOf(window[k].pose, 'right'), tipOf(s.pose, 'right')];
      return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    });
    console.log(
      `largest fingertip step over the hold and the hand-over: ${(Math.max(...tipSteps) * 100).toFixed(1)} cm`,
    );
    expect(Math.max(...tipSteps)).toBeLessThan(0.04);
    // Followed until the hold ends, then pointed at the last target through the release.
    expect(steps.at(-1)!.target).toEqual(holding.at(-1)!.target);
    expect(reads).toBe(steps.indexOf(holding.at(-1)!) + 2); // at the call, then once a step
    expect(ends[0]).toMatchObject({ heldFrames: 45, error: null });
  });

  it('turns the head no further than its limits toward a target far to the side or high up, and back after', async () => {
    for (const [target, yawWant, pitchWant] of [
      [[2.5, 0.5, 0.5], HEAD_YAW_LIMIT_DEG, null],
      [[0.4, 3, 1], null, HEAD_PITCH_LIMIT_DEG],
    ] as const) {
      agent.point({ target, hold: 0.5, startPose: pool.restPose });
      const steps = await record(pool, agent);
      const facing = steps.map((s) => headFacing(rig, fkRig(rig, s.pose)));
      const held = facing.filter((_, k) => steps[k].holding);
      for (const f of facing) {
        expect(Math.abs(deg(f.yaw))).toBeLessThanOrEqual(HEAD_YAW_LIMIT_DEG + 0.5);
        expect(Math.abs(deg(f.pitch))).toBeLessThanOrEqual(HEAD_PITCH_LIMIT_DEG + 0.5);
      }
      for (const f of held) {
        if (yawWant !== null) expect(deg(f.yaw)).toBeCloseTo(yawWant, 0);
        if (pitchWant !== null) expect(deg(f.pitch)).toBeCloseTo(pitchWant, 0);
      }
      // Back by the end to the models' own head, near where it started.
      const [first, last] = [facing[0], facing.at(-1)!];
      console.log(
        `head toward [${target.join(', ')}]: yaw/pitch ${deg(first.yaw).toFixed(1)}/${deg(first.pitch).toFixed(1)} at the first step, ` +
          `${deg(held[0].yaw).toFixed(1)}/${deg(held[0].pitch).toFixed(1)} held, ${deg(last.yaw).toFixed(1)}/${deg(last.pitch).toFixed(1)} at the end`,
      );
      expect(Math.abs(deg(last.yaw - first.yaw))).toBeLessThan(10);
      expect(Math.abs(deg(last.pitch - first.pitch))).toBeLessThan(10);
    }
  });

  it('follows an Object3D by its world position', async () => {
    const holder = new Group();
    holder.position.set(0.5, 0, 0);
    const marker = new Object3D();
    marker.position.set(-0.2, rig.rootHeight + 0.4, 2);
    holder.add(marker);
    holder.updateMatrixWorld(true);
    const g = agent.point({ target: marker, hold: 'until-release' }) as PointGesture;
    [0.3, 0.4, 2].forEach((v, c) => expect(g.target[c]).toBeCloseTo(v, 12));
    for (let k = 0; k < 10; k++) await pool.step();
    marker.position.x = 0.1; // moved in the holder, not yet in the world matrix: read fresh
    await pool.step();
    expect(g.target[0]).toBeCloseTo(0.6, 12);
    expect(g.target[1]).toBeCloseTo(0.4, 12);
    agent.stop();
  });

  it('ends the hold where the target function throws or gives no point, naming it in the end event; the agent goes on', async () => {
    for (const [fail, message] of [
      [
        () => {
          throw new Error('the marker was removed');
        },
        /^the marker was removed$/,
      ],
      [
        () => [NaN, 0, 1],
        /^point: the target function returned \[NaN, 0, 1\], not three finite numbers$/,
      ],
      [() => 'here', /^point: the target function returned "here"/],
      [() => [0, 0.5, -2], /^point: the target moved behind the character$/],
    ] as const) {
      let reads = 0;
      const target = () => (reads++ < 50 ? [0.5, 0.4, 1.8] : (fail as () => never)());
      ends.length = 0;
      agent.point({ target, hold: 'until-release' });
      const steps = await record(pool, agent, 500);
      expect(agent.busy, String(message)).toBe(false); // the hold ended without a release
      expect(ends).toHaveLength(1);
      expect(ends[0].interrupted).toBe(false);
      expect(ends[0].error?.message).toMatch(message);
      // Read at the call and once a step: the 51st read, at step 50, fails; it held from step
      // holdAt + 1 to the step before.
      expect(ends[0].heldFrames).toBe(50 - 1 - Math.round(HOLD_PHASE * pool.defaultFrames.point));
      // Pointed at the last target it could read, to the end.
      expect(steps.at(-1)!.target).toEqual([0.5, 0.4, 1.8]);
    }
    // Usable: the next point runs as ever.
    agent.point({ target: [0.5, 0.4, 1.8] });
    expect(await record(pool, agent)).toHaveLength(pool.defaultFrames.point);
    expect(ends.at(-1)!.error).toBeNull();
  });

  it('refuses at the call a target that cannot be read then, as a fixed one is refused', () => {
    expect(() =>
      agent.point({
        target: () => {
          throw new Error('not yet');
        },
      }),
    ).toThrow('not yet');
    expect(() => agent.point({ target: () => [1, 2] })).toThrow(
      /target function returned \[1, 2\]/,
    );
    expect(() => agent.point({ target: () => [0, 0.5, -2] })).toThrow(/behind the character/);
    expect(() => agent.point({ target: { x: 1 } as never })).toThrow(
      /^point: target must be three finite numbers, not \{"x":1\} \(or a function/,
    );
    expect(agent.busy).toBe(false);
  });
});

describe('holding and following with the models in a worker thread (shipped agent)', () => {
  it('gives the in-thread poses and end events step for step', async () => {
    const trace = async (pool: AgentPool) => {
      const agent = pool.agents[0];
      const ends: GestureEnd[] = [];
      agent.onEnd((e) => ends.push(e));
      let reads = 0;
      agent.point({ target: () => [0.6 - reads++ / rig.fps, 0.45, 1.8], arm: 'right', hold: 1 });
      const poses: number[][] = [];
      while (agent.busy) {
        await pool.step();
        poses.push([...agent.pose, ...agent.description]);
      }
      pool.dispose();
      return { poses, ends };
    };
    const here = await trace(await AgentPool.load(models, rig, { aimCorrection: true }));
    const there = await trace(
      await AgentPool.load(models, rig, { aimCorrection: true, worker: true }),
    );
    expect(there.ends).toEqual(here.ends);
    expect(there.ends[0]).toMatchObject({ heldFrames: rig.fps, error: null });
    expect(there.poses).toHaveLength(here.poses.length);
    const worst = Math.max(
      ...here.poses.map((p, k) => Math.max(...p.map((v, c) => Math.abs(v - there.poses[k][c])))),
    );
    expect(worst).toBeLessThan(1e-9);
  });
});
