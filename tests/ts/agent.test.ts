/** The runtime against the tiny ONNX fixtures: parity with torch, the gesture API, starts, styles, bad manifests. */
import { cpSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { AgentPool } from '../../src/agent/index.ts';
import { AimCorrector } from '../../src/agent/aimCorrection.ts';
import {
  canonicalRig as rig,
  encodePose,
  fkRig,
  gestureCues,
  pointDirection,
} from '../../src/rig/index.ts';
import { angleBetween, mulVec } from '../../src/rig/quat.ts';
import { loadFixture } from './helpers.ts';
import {
  editedReader,
  idleStance,
  loadTiny,
  singleStateDir,
  tinyDir,
  worstParityDiff,
  type Parity,
} from './tinyAgent.ts';

const load = (options = {}) => loadTiny(options);
const loadEdited = (edit: (m: any) => void, options = {}) =>
  AgentPool.load(editedReader(edit), rig, options);
const clamp01 = (xs: ArrayLike<number>) => Array.from(xs, (v) => Math.min(1, Math.max(0, v)));
const maxDiff = (a: ArrayLike<number>, b: ArrayLike<number>) =>
  Math.max(...Array.from(a, (v, k) => Math.abs(v - b[k])));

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
    // reached: with the state reset, their first actions are the same.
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
    expect(
      maxDiff(encodePose(a.codec, a.agents[0].pose), encodePose(b.codec, b.agents[0].pose)),
    ).toBeLessThan(1e-6);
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
    expect(pool.styles).toEqual([
      { name: 'tiny-point-a', type: 'point' },
      { name: 'tiny-point-b', type: 'point' },
      { name: 'tiny-wave', type: 'wave' },
    ]);
    pool.addStyle({ name: 'fitted', type: 'wave', vector: [0.5, -0.25] });
    expect(pool.styles.at(-1)).toEqual({ name: 'fitted', type: 'wave' });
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

describe('manifest checks', () => {
  const copyWith = (file: string) => {
    const d = mkdtempSync(join(tmpdir(), 'rlanimate-agent-'));
    cpSync(tinyDir, d, { recursive: true });
    writeFileSync(join(d, file), 'not a model');
    return d;
  };
  it.each([
    ['another rig', (m: any) => (m.rigSha256 = '00'), /trained for rig/],
    [
      'a format-1 manifest',
      (m: any) => (m.formatVersion = 1),
      /format version 1 predates the condition input \(style, start pose and cues\) of format 2; re-export/,
    ],
    ['a later format', (m: any) => (m.formatVersion = 3), /format version 3 is not supported/],
    [
      'a renamed input',
      (m: any) => (m.models.behaviour.inputs[0].name = 'goal'),
      /behaviour inputs are \[goal/,
    ],
    [
      'an animation model without the start',
      (m: any) => m.models.animation.inputs.pop(),
      /animation inputs are \[h,g,z\], expected \[h,g,z,start\]/,
    ],
    [
      'a wrong size',
      (m: any) => (m.sizes.h = 9),
      /behaviour.h_prev has 8 features but sizes say 9/,
    ],
    [
      'a condition layout that leaves a part out',
      (m: any) => m.condition.layout.pop(),
      /condition.layout holds \[style,start\], expected style, start and cues once each/,
    ],
    [
      'a condition part of the wrong width',
      (m: any) => (m.condition.layout[0].size = 3),
      /condition.layout gives style 3 numbers, expected 2/,
    ],
    [
      'a condition wider than its parts',
      (m: any) => (m.sizes.condition = 50),
      /condition.layout adds up to 49, but sizes.condition is 50/,
    ],
    [
      'other cue constants',
      (m: any) => (m.condition.cues.tempoFrames = 60),
      /condition.cues.tempoFrames is 60, but this library computes the cues with 90/,
    ],
    [
      'a style named twice',
      (m: any) => (m.styles[1].name = m.styles[0].name),
      /styles\[1\]: the name 'tiny-point-a' is used twice/,
    ],
    [
      'a style of an unknown type',
      (m: any) => (m.styles[2].type = 'dance'),
      /styles\[2\] 'tiny-wave' has type "dance", not point or wave/,
    ],
    [
      'a style vector of the wrong size',
      (m: any) => m.styles[0].vector.push(0),
      /styles\[0\] 'tiny-point-a' has a vector of 3 numbers, but the agent's styles have 2/,
    ],
    [
      'a style vector that is not finite',
      (m: any) => (m.styles[0].vector[0] = null),
      /styles\[0\] 'tiny-point-a' has a vector entry 0 that is not a finite number/,
    ],
    [
      'a default style not in the table',
      (m: any) => (m.defaultStyles.point = 'gone'),
      /defaultStyles.point names 'gone', which is not in styles/,
    ],
    [
      'a default style of the other type',
      (m: any) => (m.defaultStyles.wave = 'tiny-point-b'),
      /defaultStyles.wave names 'tiny-point-b', a point style/,
    ],
    [
      'no default for a type with styles',
      (m: any) => delete m.defaultStyles.wave,
      /defaultStyles.wave is missing/,
    ],
    [
      'a rest pose of the wrong length',
      (m: any) => m.restPose.pop(),
      /restPose must hold 67 rotations, one per rig joint/,
    ],
    [
      'a rest pose that is not rotations',
      (m: any) => (m.restPose[12] = [2, 0, 0, 0]),
      /restPose\[12\] \(\w+\) is not a unit rotation/,
    ],
  ])('%s is refused', async (_n, edit, message) => {
    await expect(loadEdited(edit)).rejects.toThrow(message);
  });
  it('a replaced model file or a missing folder is refused', async () => {
    await expect(loadTiny({}, copyWith('animation.onnx'))).rejects.toThrow(
      /animation.onnx does not match agent.json/,
    );
    await expect(loadTiny({}, join(tinyDir, 'nope'))).rejects.toThrow(/cannot read/);
  });
});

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

describe('the fused step model', () => {
  it('gives the three files’ actions, one call a frame', async () => {
    const parity = loadFixture<Parity>('agent-tiny/parity.json');
    const fused = await load();
    const three = await load({ fused: false });
    expect(fused.fused).toBe(true);
    expect(three.fused).toBe(false);
    for (const pool of [fused, three])
      pool.resetState(0, pool.conditionLayout.start(Float32Array.from(parity.conditions[0])));
    let worst = 0;
    for (let t = 0; t < parity.steps; t++) {
      const step = [parity.objectives[t], parity.noise[t], parity.conditions[t]] as const;
      const a = Float32Array.from(await fused.stepObjectives(...step));
      const b = await three.stepObjectives(...step);
      worst = Math.max(worst, maxDiff(a, b));
    }
    expect(worst).toBeLessThan(1e-5);
  });
  const withStep = (edit: (step: any) => void) => loadEdited((m) => edit(m.models.step));
  it('refuses a manifest whose step model has the wrong inputs', async () => {
    await expect(withStep((s) => (s.inputs[0].name = 'objective'))).rejects.toThrow(
      /the fused step model must map one packed row, state, to one, next/,
    );
  });
  it('refuses a step layout that leaves a part out, sizes one wrongly, or does not add up', async () => {
    await expect(withStep((s) => s.layout.state.pop())).rejects.toThrow(
      /the step's state row holds \[objective,condition,action_prev,h_prev,g_prev,z_prev\], expected/,
    );
    await expect(withStep((s) => (s.layout.next[1].size = 9))).rejects.toThrow(
      /the step's next row gives h 9 numbers, expected 8/,
    );
    await expect(withStep((s) => (s.inputs[0].shape[1] = 74))).rejects.toThrow(
      /the step's state is \[B, 74\], but its layout adds up to 124/,
    );
  });
  it('reads its rows by the layout, in whatever order agent.json gives the parts', async () => {
    // Reordering the layout without re-exporting the model must change the actions: the
    // runtime follows the manifest rather than assuming an order.
    const parity = loadFixture<Parity>('agent-tiny/parity.json');
    const swapped = await withStep((s) => s.layout.state.reverse());
    const a = await swapped.stepObjectives(
      parity.objectives[0],
      parity.noise[0],
      parity.conditions[0],
    );
    expect(maxDiff(a, parity.actions[0])).toBeGreaterThan(1e-3);
  });
});

describe('a single-state agent (it feeds back the real description)', () => {
  it.each([
    ['the fused step model', true],
    ['the three files', false],
  ])('reproduces torch over 100 steps through %s', async (_name, fused) => {
    const parity = loadFixture<Parity>('agent-tiny-single-state/parity.json');
    const pool = await loadTiny({ fused }, singleStateDir);
    expect(pool.manifest.posteriorInput).toBe('previous-real-description');
    expect(pool.fused).toBe(fused);
    expect(await worstParityDiff(pool, parity)).toBeLessThan(1e-4);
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
        expect(corrector.apply(pose, 'left', target)).toBe(1);
        expect(finger(pose, target).deg).toBeLessThan(1);
        expect(handLineDeg(pose, target)).toBeGreaterThan(5); // it is the finger that is aimed
        checked++;
      }
    expect(checked).toBeGreaterThan(12);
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
    expect(new AimCorrector(rig).apply(expected, 'left', target)).toBe(1);
    expect(maxDiff(aimed, expected)).toBeLessThan(1e-9);
  });
});
