/** The pool's fixed-timestep clock: agents step at 30 Hz whatever the display rate, and displays interpolate. */
import { describe, expect, it, vi } from 'vitest';
import { SeededRandom } from '../../src/data/random.ts';
import { StepClock } from '../../src/agent/stepClock.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { angleBetween } from '../../src/rig/quat.ts';
import { loadTiny } from './tinyAgent.ts';

const STEP = 1 / 30;

/** Simulated seconds at the update during which a 75-frame point ends, driven by `delta()`. */
async function endTime(delta: () => number): Promise<{ ended: number; steps: number }> {
  const pool = await loadTiny();
  const agent = pool.agents[0];
  let now = 0,
    ended = -1,
    steps = 0;
  agent.onEnd(() => (ended = now));
  pool.onStep(() => steps++);
  agent.point({ target: [0.6, 0.5, 1.8], frames: 75 });
  while (ended < 0 && now < 5) {
    const d = delta();
    now += d;
    await pool.update(d);
  }
  expect(pool.droppedSteps).toBe(0);
  return { ended, steps };
}

describe('AgentPool.update', () => {
  const rng = new SeededRandom(11);
  it.each([
    ['60 Hz', () => 1 / 60],
    ['10 Hz', () => 0.1],
    ['irregular, 30 to 250 Hz', () => rng.uniform(0.004, STEP)],
  ])('a 75-frame gesture ends after 2.5 s at %s, within one step', async (_name, delta) => {
    const { ended, steps } = await endTime(delta);
    expect(steps).toBe(75);
    expect(ended).toBeGreaterThanOrEqual(2.5 - 1e-9);
    expect(ended - 2.5).toBeLessThanOrEqual(STEP);
  });

  it('runs at most its cap of steps for a stall, drops the rest and counts them', async () => {
    const pool = await loadTiny({ maxStepsPerUpdate: 4 });
    pool.agents[0].wave({ arm: 'left', exaggeration: 0.5, frames: 60 });
    expect(await pool.update(1)).toBe(4); // 30 owed
    expect(pool.droppedSteps).toBe(26);
    expect(pool.agents[0].active?.t).toBe(4);
    expect(await pool.update(STEP)).toBe(1);
  });

  it('takes the time of a call made while one is in flight', async () => {
    const pool = await loadTiny();
    pool.agents[0].wave({ arm: 'left', exaggeration: 0.5, frames: 60 });
    const first = pool.update(STEP);
    const second = pool.update(STEP);
    expect(second).toBe(first);
    expect(await second).toBe(2);
    expect(pool.agents[0].active?.t).toBe(2);
  });

  it('shows each agent between its last two stepped poses, by the time into the next step', async () => {
    const pool = await loadTiny();
    const agent = pool.agents[0];
    const stepped: Float64Array[] = [Float64Array.from(agent.pose)];
    pool.onStep(() => stepped.push(Float64Array.from(agent.pose)));
    agent.point({ target: [0.6, 0.5, 1.8], frames: 30 });
    let checked = 0;
    for (let k = 0; k < 40; k++) {
      const ran = await pool.update(1 / 60);
      if (ran > 0 || stepped.length < 3) continue;
      // Half a step since the latest: halfway, joint by joint, along the shorter arc.
      const [a, b] = stepped.slice(-2);
      for (let j = 0; j < rig.joints.length; j++) {
        const whole = angleBetween(a, j * 4, b, j * 4);
        expect(angleBetween(a, j * 4, agent.displayPose, j * 4)).toBeCloseTo(whole / 2, 6);
        expect(angleBetween(agent.displayPose, j * 4, b, j * 4)).toBeCloseTo(whole / 2, 6);
      }
      expect(Array.from(agent.displayPose)).not.toEqual(Array.from(b));
      checked++;
    }
    expect(checked).toBeGreaterThan(10);
    // step() shows the stepped pose itself.
    await pool.step();
    expect(Array.from(agent.displayPose)).toEqual(Array.from(agent.pose));
  });

  it('takes a zero, negative or non-finite time as 0 in a render loop, warning once', async () => {
    const pool = await loadTiny();
    const warn = vi.spyOn(console, 'warn').mockImplementation(() => {});
    try {
      expect(await pool.update(-0.0029)).toBe(0);
      expect(await pool.update(0)).toBe(0);
      expect(await pool.update(Number.NaN)).toBe(0);
      expect(await pool.update(Number.POSITIVE_INFINITY)).toBe(0);
      expect(warn).toHaveBeenCalledTimes(1);
      expect(String(warn.mock.calls[0][0])).toContain('NaN was taken as 0');
      // Time still counts after them.
      expect(await pool.update(STEP * 2.01)).toBe(2);
    } finally {
      warn.mockRestore();
    }
  });

  it('counts the steps a huge stall drops as a finite number', async () => {
    const pool = await loadTiny();
    expect(await pool.update(Number.MAX_VALUE)).toBe(8);
    expect(Number.isFinite(pool.droppedSteps)).toBe(true);
    expect(pool.droppedSteps).toBeGreaterThan(1e9);
    expect(await pool.update(STEP * 1.01)).toBe(1);
  });
});

describe('StepClock', () => {
  it('owes whole steps, keeps the fraction, and refuses a bad cap', () => {
    const clock = new StepClock(STEP, 4);
    clock.advance(STEP * 2.5);
    expect([clock.take(), clock.take(), clock.take()]).toEqual([true, true, false]);
    expect(clock.fraction).toBeCloseTo(0.5, 9);
    expect(() => new StepClock(STEP, 0)).toThrow(
      'the cap on owed steps must be a positive integer',
    );
  });
});
