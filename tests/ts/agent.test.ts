/** The runtime against the tiny ONNX fixture: parity with torch, the episode API, bad manifests. */
import { cpSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { AgentPool } from '../../src/agent/index.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { canonicalRig as rig, fkRig } from '../../src/rig/index.ts';
import { mulVec } from '../../src/rig/quat.ts';
import { loadFixture, repoRoot } from './helpers.ts';

const dir = join(repoRoot, 'tests/fixtures/agent-tiny');
const load = async (d = dir, options = {}) => AgentPool.load(directoryReader(d), rig, options);

/** The largest difference from torch's actions over a parity fixture's steps. */
interface Parity {
  steps: number;
  objectives: number[][];
  noise: number[][];
  actions: number[][];
}
async function worstParityDiff(pool: AgentPool, parity: Parity) {
  let worst = 0;
  for (let t = 0; t < parity.steps; t++) {
    const actions = await pool.stepObjectives(parity.objectives[t], parity.noise[t]);
    for (let k = 0; k < 45; k++)
      worst = Math.max(worst, Math.abs(actions[k] - parity.actions[t][k]));
  }
  return worst;
}

describe('AgentPool on the tiny fixture agent', () => {
  it('reproduces torch over 100 steps within 1e-4', async () => {
    const parity = loadFixture('agent-tiny/parity.json');
    const pool = await load();
    expect(await worstParityDiff(pool, parity)).toBeLessThan(1e-4);
  });

  it('refuses a pool size that is not a positive integer', async () => {
    for (const size of [0, 2.5, -1])
      await expect(load(dir, { size })).rejects.toThrow(
        `pool size must be a positive integer, not ${size}`,
      );
  });

  it('steps a batch of agents and keeps each its own state', async () => {
    const pool = await load(dir, { size: 3 });
    pool.agents[0].point({ target: [1, 0.5, 1.5] });
    pool.agents[2].wave({ arm: 'right', exaggeration: 0.6 });
    const before = Float64Array.from(pool.agents[1].pose);
    for (let i = 0; i < 5; i++) await pool.step();
    expect(Array.from(pool.agents[1].pose)).toEqual(Array.from(before));
    expect(pool.agents[0].active?.t).toBe(5);
    expect(pool.agents[0].pose.every(Number.isFinite)).toBe(true);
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
      const pool = await load(dir, options);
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
  ])('%s is refused clearly', async (_n, call, message) => {
    const pool = await load();
    expect(() => call(pool)).toThrow(message);
    expect(pool.agents[0].busy).toBe(false);
  });
});

describe('manifest checks', () => {
  const broken = (edit: (m: any) => void, file = 'agent.json') => {
    const d = mkdtempSync(join(tmpdir(), 'rlanimate-agent-'));
    cpSync(dir, d, { recursive: true });
    if (file === 'agent.json') {
      const m = JSON.parse(readFileSync(join(d, 'agent.json'), 'utf8'));
      edit(m);
      writeFileSync(join(d, 'agent.json'), JSON.stringify(m));
    } else {
      writeFileSync(join(d, file), 'not a model');
    }
    return d;
  };
  it.each([
    ['another rig', broken((m) => (m.rigSha256 = '00')), /trained for rig/],
    [
      'a renamed input',
      broken((m) => (m.models.behaviour.inputs[0].name = 'goal')),
      /behaviour inputs are \[goal/,
    ],
    [
      'a wrong size',
      broken((m) => (m.sizes.h = 9)),
      /behaviour.h_prev has 8 features but sizes say 9/,
    ],
    [
      'a replaced model file',
      broken(() => {}, 'animation.onnx'),
      /animation.onnx does not match agent.json/,
    ],
    ['a missing folder', join(dir, 'nope'), /cannot read/],
  ])('%s is refused', async (_n, d, message) => {
    await expect(load(d)).rejects.toThrow(message);
  });
});

describe('hand shapes', () => {
  // A manifest with a made-up pointing shape: the left middle finger bent 90 degrees.
  const withShapes = (edit: (shapes: any) => void) => {
    const m = JSON.parse(readFileSync(join(dir, 'agent.json'), 'utf8'));
    const joints = { left: ['LeftHandMiddle1'], right: ['RightHandMiddle1'] };
    const at = (name: string) =>
      Array.from(rig.neutral.subarray(rig.index(name) * 4, rig.index(name) * 4 + 4));
    const bent = [Math.SQRT1_2, 0, 0, -Math.SQRT1_2];
    m.handShapes = {
      joints,
      point: { left: [bent], right: [at('RightHandMiddle1')] },
      wave: { left: [at('LeftHandMiddle1')], right: [at('RightHandMiddle1')] },
    };
    edit(m.handShapes);
    const read = directoryReader(dir);
    return async (file: string) =>
      file === 'agent.json' ? new TextEncoder().encode(JSON.stringify(m)) : read(file);
  };
  it('blends the behaviour’s finger pose in by progress: full mid-gesture, neutral at the end', async () => {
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
    expect(seen[19]).toEqual(Array.from(rig.neutral.subarray(j, j + 4))); // t/N = 1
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

describe('the fused step model', () => {
  it('gives the three files’ actions, one call a frame', async () => {
    const parity = loadFixture('agent-tiny/parity.json');
    const fused = await load(dir, { size: 1 });
    const three = await AgentPool.load(directoryReader(dir), rig, { fused: false });
    expect(fused.models.step).not.toBeNull();
    let worst = 0;
    for (let t = 0; t < parity.steps; t++) {
      const a = Float32Array.from(
        await fused.stepObjectives(parity.objectives[t], parity.noise[t]),
      );
      const b = await three.stepObjectives(parity.objectives[t], parity.noise[t]);
      for (let k = 0; k < 45; k++) worst = Math.max(worst, Math.abs(a[k] - b[k]));
    }
    expect(worst).toBeLessThan(1e-5);
  });
  const withStep = async (edit: (step: any) => void) => {
    const d = mkdtempSync(join(tmpdir(), 'rlanimate-step-'));
    cpSync(dir, d, { recursive: true });
    const m = JSON.parse(readFileSync(join(d, 'agent.json'), 'utf8'));
    edit(m.models.step);
    writeFileSync(join(d, 'agent.json'), JSON.stringify(m));
    return load(d);
  };
  it('refuses a manifest whose step model has the wrong inputs', async () => {
    await expect(withStep((s) => (s.inputs[0].name = 'objective'))).rejects.toThrow(
      /the fused step model must map one packed row, state, to one, next/,
    );
  });
  it('refuses a step layout that leaves a part out, sizes one wrongly, or does not add up', async () => {
    await expect(withStep((s) => s.layout.state.pop())).rejects.toThrow(
      /the step's state row holds \[objective,action_prev,h_prev,g_prev,z_prev\], expected/,
    );
    await expect(withStep((s) => (s.layout.next[1].size = 9))).rejects.toThrow(
      /the step's next row gives h 9 numbers, expected 8/,
    );
    await expect(withStep((s) => (s.inputs[0].shape[1] = 74))).rejects.toThrow(
      /the step's state is \[B, 74\], but its layout adds up to 75/,
    );
  });
  it('reads its rows by the layout, in whatever order agent.json gives the parts', async () => {
    // Reordering the layout without re-exporting the model must change the actions: the
    // runtime follows the manifest rather than assuming an order.
    const parity = loadFixture('agent-tiny/parity.json');
    const swapped = await withStep((s) => s.layout.state.reverse());
    const a = await swapped.stepObjectives(parity.objectives[0], parity.noise[0]);
    expect(
      Math.max(...Array.from(a, (v, k) => Math.abs(v - parity.actions[0][k]))),
    ).toBeGreaterThan(1e-3);
  });
});

describe('a single-state agent (it feeds back the real description)', () => {
  const single = join(repoRoot, 'tests/fixtures/agent-tiny-single-state');
  it.each([
    ['the fused step model', true],
    ['the three files', false],
  ])('reproduces torch over 100 steps through %s', async (_name, fused) => {
    const parity = loadFixture('agent-tiny-single-state/parity.json');
    const pool = await load(single, { fused });
    expect(pool.manifest.posteriorInput).toBe('previous-real-description');
    expect(pool.models.step !== null && fused).toBe(fused);
    expect(await worstParityDiff(pool, parity)).toBeLessThan(1e-4);
  });
});

describe('gaze', () => {
  it('turns the eyes towards the pointing target, by up to 35 degrees, and back at the end', async () => {
    const pool = await load();
    const agent = pool.agents[0];
    const target = [0.6, 0.6, 2.5];
    const eye = rig.index('LeftEye');
    const neutralEye = Array.from(rig.neutral.subarray(eye * 4, eye * 4 + 4));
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
    withoutGaze.set(neutralEye, eye * 4);
    const turned = eyeError(withoutGaze) - eyeError(agent.pose);
    expect(turned).toBeCloseTo(Math.min(35, eyeError(withoutGaze)), 3);
    while (agent.busy) await pool.step();
    expect(Array.from(agent.pose.subarray(eye * 4, eye * 4 + 4))).toEqual(neutralEye);
  });
});
