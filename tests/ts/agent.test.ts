/**
 * The runtime against the tiny ONNX fixtures: parity with torch, the gesture API, where a
 * gesture starts, styles and cues.
 */
import { describe, expect, it } from 'vitest';
import type { AgentPool } from '../../src/agent/index.ts';
import { canonicalRig as rig, encodePose, fkRig, gestureCues } from '../../src/rig/index.ts';
import { angleBetween } from '../../src/rig/quat.ts';
import { loadFixture } from '../support/helpers.ts';
import { idleStance, worstParityDiff, type Parity } from './tinyAgent.ts';
import { clamp01, load, loadEdited, maxDiff } from './tinyPool.ts';

describe('AgentPool on the tiny fixture agent', () => {
  it('reproduces torch over 100 steps within 1e-4, with the conditions given per step', async () => {
    const parity = loadFixture<Parity>('agent-tiny/parity.json');
    // The fixture changes the condition halfway: the replay must read it at every step.
    expect(new Set(parity.conditions.map((c) => c.join())).size).toBe(2);
    expect(await worstParityDiff(await load(), parity)).toBeLessThan(1e-4);
  });

  it('refuses a pool size that is not a positive integer', async () => {
    for (const size of [0, 2.5, -1])
      await expect(load({ size })).rejects.toThrow(
        `pool size must be a positive integer, not ${size}`,
      );
  });

  it('steps a batch of agents and keeps each its own state', async () => {
    const pool = await load({ size: 3 });
    pool.agents[0].point({ target: [1, 0.5, 1.5] });
    pool.agents[2].wave({ arm: 'right', exaggeration: 0.6 });
    const before = Float64Array.from(pool.agents[1].pose);
    for (let i = 0; i < 5; i++) await pool.step();
    expect(Array.from(pool.agents[1].pose)).toEqual(Array.from(before));
    expect(pool.agents[0].active?.t).toBe(5);
    expect(pool.agents[0].pose.every(Number.isFinite)).toBe(true);
    expect(maxDiff(pool.agents[0].pose, before)).toBeGreaterThan(1e-3);
  });

  it('ends a gesture with an event, runs queued gestures, and reports interruptions', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    const ends: { type: string; frames: number; interrupted: boolean }[] = [];
    agent.onEnd((e) =>
      ends.push({ type: e.gesture.type, frames: e.frames, interrupted: e.interrupted }),
    );
    agent.point({ target: [0.5, 0.4, 2], frames: 4 });
    agent.wave({ arm: 'left', exaggeration: 0.3, frames: 3 }, true);
    for (let i = 0; i < 7; i++) await pool.step();
    expect(ends).toEqual([
      { type: 'point', frames: 4, interrupted: false },
      { type: 'wave', frames: 3, interrupted: false },
    ]);
    agent.point({ target: [0.5, 0.4, 2], frames: 10 });
    await pool.step();
    agent.point({ target: [-0.5, 0.4, 2], frames: 10 });
    expect(ends.at(-1)).toEqual({ type: 'point', frames: 1, interrupted: true });
    expect(agent.active?.gesture).toMatchObject({ arm: 'right' });
  });

  it('seeded sampling is repeatable and differs from the mean', async () => {
    const run = async (options: object) => {
      const pool = await load(options);
      pool.agents[0].wave({ arm: 'left', exaggeration: 0.5, frames: 8 });
      for (let i = 0; i < 6; i++) await pool.step();
      return Array.from(pool.agents[0].pose);
    };
    const a = await run({ sampleSeed: 3 });
    expect(await run({ sampleSeed: 3 })).toEqual(a);
    expect(await run({})).not.toEqual(a);
  });

  it.each([
    [
      'NaN target',
      (p: AgentPool) => p.agents[0].point({ target: [Number.NaN, 0, 1] }),
      /three finite numbers/,
    ],
    [
      'target at the shoulder',
      (p: AgentPool) => p.agents[0].point({ target: [0.2066, 0.469, 0], arm: 'left' }),
      /at the shoulder/,
    ],
    [
      'target behind the body',
      (p: AgentPool) => p.agents[0].point({ target: [0, 0.5, -2] }),
      /behind the character/,
    ],
    [
      'bad exaggeration',
      (p: AgentPool) => p.agents[0].wave({ arm: 'left', exaggeration: 2 }),
      /exaggeration must be a number in \[0, 1\]/,
    ],
    [
      'bad arm',
      (p: AgentPool) => p.agents[0].wave({ arm: 'middle' as 'left', exaggeration: 0.5 }),
      /arm must be 'left' or 'right'/,
    ],
    [
      'zero frames',
      (p: AgentPool) => p.agents[0].wave({ arm: 'left', exaggeration: 0.5, frames: 0 }),
      /frames must be an integer/,
    ],
    [
      'an unknown style',
      (p: AgentPool) => p.agents[0].point({ target: [0.5, 0.4, 2], style: 'jaunty' }),
      /unknown style 'jaunty'; the styles are tiny-point-a \(point\), tiny-point-b \(point\), tiny-wave \(wave\)/,
    ],
    [
      'a style of the other gesture',
      (p: AgentPool) => p.agents[0].wave({ arm: 'left', exaggeration: 0.5, style: 'tiny-point-a' }),
      /style 'tiny-point-a' is a point style, not a wave style/,
    ],
    [
      'a start pose of the wrong size',
      (p: AgentPool) =>
        p.agents[0].point({ target: [0.5, 0.4, 2], startPose: new Float64Array(12) }),
      /startPose must be a local pose of 67 rotations \(268 numbers\), not 12 numbers/,
    ],
    [
      'a start pose that is not rotations',
      (p: AgentPool) =>
        p.agents[0].point({
          target: [0.5, 0.4, 2],
          startPose: new Float64Array(rig.joints.length * 4),
        }),
      /startPose: joint 0 \(Hips\) is not a unit rotation/,
    ],
  ])('%s is refused clearly', async (_n, call, message) => {
    const pool = await load();
    expect(() => call(pool)).toThrow(message);
    expect(pool.agents[0].busy).toBe(false);
  });
});

describe('where a gesture starts', () => {
  const stance = idleStance();
  const withStance = (options = {}) =>
    loadEdited((m) => {
      m.restPose = Array.from({ length: rig.joints.length }, (_, j) =>
        Array.from(stance.subarray(j * 4, j * 4 + 4)),
      );
    }, options);

  it('agents begin in the manifest’s restPose, and a gesture starts from it', async () => {
    const pool = await withStance();
    const agent = pool.agents[0];
    expect(maxDiff(agent.pose, stance)).toBeLessThan(1e-6);
    expect(maxDiff(agent.displayPose, stance)).toBeLessThan(1e-6);
    agent.point({ target: [0.6, 0.5, 1.8], frames: 10 });
    await pool.step();
    const start = pool.conditionLayout.start(agent.condition);
    expect(maxDiff(start, clamp01(encodePose(pool.codec, stance)))).toBeLessThan(1e-6);
    // Outside the action the stance stays: the bent knee.
    const knee = rig.index('LeftLeg') * 4;
    expect(maxDiff(agent.pose.subarray(knee, knee + 4), stance.subarray(knee, knee + 4))).toBe(0);
  });

  it('a gesture starts from the current pose with the recurrent state reset', async () => {
    // One agent waves after 9 steps of pointing; another, fresh, waves from the pose the first
    // reached: with the state reset, their actions are the same. The interrupting wave's first
    // poses are blended in from the pose it found (over 8 steps); after them the poses agree.
    const a = await load();
    a.agents[0].point({ target: [0.6, 0.5, 1.8], frames: 20 });
    for (let t = 0; t < 9; t++) await a.step();
    const reached = Float64Array.from(a.agents[0].pose);
    const wave = { arm: 'right' as const, exaggeration: 0.7, frames: 30 };
    a.agents[0].wave(wave);
    await a.step();
    const b = await load();
    b.agents[0].wave({ ...wave, startPose: reached });
    await b.step();
    const start = a.conditionLayout.start(a.agents[0].condition);
    expect(maxDiff(start, clamp01(encodePose(a.codec, reached)))).toBeLessThan(1e-6);
    const shown = (p: Float64Array) => encodePose(a.codec, p);
    const fromReached = maxDiff(shown(a.agents[0].pose), shown(reached));
    expect(fromReached).toBeLessThan(maxDiff(shown(b.agents[0].pose), shown(reached)) + 1e-9);
    for (let t = 0; t < 8; t++) {
      await a.step();
      await b.step();
    }
    expect(maxDiff(shown(a.agents[0].pose), shown(b.agents[0].pose))).toBeLessThan(1e-6);
    // The pointing moved the body: the two waves start away from the rest pose.
    expect(maxDiff(reached, rig.neutral)).toBeGreaterThan(1e-3);
  });

  it('starts from a pose the caller gives, and keeps its joints outside the action after', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    agent.point({ target: [0.6, 0.5, 1.8], frames: 6, startPose: stance });
    expect(maxDiff(agent.pose, stance)).toBeLessThan(1e-12); // shown at once, before a step
    while (agent.busy) await pool.step();
    agent.wave({ arm: 'left', exaggeration: 0.4, frames: 6 });
    for (let t = 0; t < 3; t++) await pool.step();
    const knee = rig.index('LeftLeg') * 4;
    expect(Array.from(agent.pose.subarray(knee, knee + 4))).toEqual(
      Array.from(stance.subarray(knee, knee + 4)),
    );
  });

  it('a gesture begun while a step is in flight starts after it, from where it leads', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    agent.point({ target: [0.6, 0.5, 1.8], frames: 20 });
    await pool.step();
    let inFlight = pool.step();
    await expect(pool.step()).rejects.toThrow('a step is in flight: await it');
    agent.wave({ arm: 'left', exaggeration: 0.4, frames: 10 });
    await inFlight;
    const reached = Float64Array.from(agent.pose);
    await pool.step();
    const start = () => pool.conditionLayout.start(agent.condition);
    expect(maxDiff(start(), clamp01(encodePose(pool.codec, reached)))).toBeLessThan(1e-6);
    expect(agent.active?.t).toBe(1);
    // A given start pose begun meanwhile is shown at once and kept over the step in flight.
    inFlight = pool.step();
    agent.point({ target: [0.6, 0.5, 1.8], frames: 10, startPose: stance });
    await inFlight;
    expect(maxDiff(agent.pose, stance)).toBeLessThan(1e-12);
    await pool.step();
    expect(maxDiff(start(), clamp01(encodePose(pool.codec, stance)))).toBeLessThan(1e-6);
  });

  it('folds the hips of a start pose into the spine and legs, as the training clips are', async () => {
    const pool = await load();
    const turned = Float64Array.from(rig.neutral);
    turned.set([Math.cos(0.2), 0, Math.sin(0.2), 0], 0); // the hips turned 23 degrees
    pool.agents[0].point({ target: [0.6, 0.5, 1.8], startPose: turned });
    expect(Array.from(pool.agents[0].pose.subarray(0, 4))).toEqual([1, 0, 0, 0]);
    const spine = fkRig(rig, pool.agents[0].pose).rotations.subarray(rig.index('Spine') * 4);
    expect(angleBetween(spine, 0, turned, 0)).toBeLessThan(1e-9);
  });
});

describe('styles and cues', () => {
  it('a gesture’s condition holds its style (the type’s default unless named) and its cues', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    const vector = (name: string) => pool.manifest.styles.find((s) => s.name === name)!.vector;
    const target = [0.3, 0.6, 0.5];
    agent.point({ target, frames: 45 });
    await pool.step();
    expect(
      maxDiff(pool.conditionLayout.style(agent.condition), vector('tiny-point-a')),
    ).toBeLessThan(1e-7);
    const cues = gestureCues(rig, { type: 'point', target, arm: 'left' }, 45);
    expect(maxDiff(agent.condition.subarray(-2), cues)).toBeLessThan(1e-6);
    expect(cues[0]).toBeGreaterThan(0.5); // a near target: its nearness shows
    agent.point({ target, frames: 45, style: 'tiny-point-b' });
    await pool.step();
    expect(
      maxDiff(pool.conditionLayout.style(agent.condition), vector('tiny-point-b')),
    ).toBeLessThan(1e-7);
    agent.wave({ arm: 'left', exaggeration: 0.5, frames: 180 });
    await pool.step();
    expect(maxDiff(agent.condition.subarray(-2), [0, Math.log(2)])).toBeLessThan(1e-6);
  });

  it('lists the styles, takes added ones by name, and refuses a duplicate or a bad vector', async () => {
    const pool = await load();
    // A style without a label is labelled by its name.
    expect(pool.styles).toEqual([
      { name: 'tiny-point-a', type: 'point', label: 'tiny-point-a' },
      { name: 'tiny-point-b', type: 'point', label: 'tiny-point-b' },
      { name: 'tiny-wave', type: 'wave', label: 'tiny-wave' },
    ]);
    pool.addStyle({ name: 'fitted', type: 'wave', vector: [0.5, -0.25], label: 'Fitted wave' });
    expect(pool.styles.at(-1)).toEqual({ name: 'fitted', type: 'wave', label: 'Fitted wave' });
    pool.agents[0].wave({ arm: 'right', exaggeration: 0.5, style: 'fitted' });
    await pool.step();
    expect(Array.from(pool.conditionLayout.style(pool.agents[0].condition))).toEqual([0.5, -0.25]);
    expect(() => pool.addStyle({ name: 'fitted', type: 'wave', vector: [0, 0] })).toThrow(
      "a style named 'fitted' exists already",
    );
    expect(() => pool.addStyle({ name: 'long', type: 'point', vector: [0, 0, 0] })).toThrow(
      "style 'long' has a vector of 3 numbers, but the agent's styles have 2",
    );
    expect(() => pool.addStyle({ name: 'nan', type: 'point', vector: [0, Number.NaN] })).toThrow(
      "style 'nan' has a vector entry 1 that is not a finite number",
    );
  });
});
