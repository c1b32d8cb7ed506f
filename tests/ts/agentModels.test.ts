/**
 * The agent's files on the tiny fixtures: the manifests it refuses, the fused step model against
 * the three files, a single-state agent.
 */
import { cpSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { AgentPool, loadModels, portrayBatch, type ModelReader } from '../../src/agent/index.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { loadFixture } from '../support/helpers.ts';
import { loadTiny, singleStateDir, tinyDir, worstParityDiff, type Parity } from './tinyAgent.ts';
import { load, loadEdited, maxDiff } from './tinyPool.ts';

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
    await expect(loadTiny({}, copyWith('step.onnx'))).rejects.toThrow(
      /step.onnx does not match agent.json/,
    );
    await expect(loadTiny({ fused: false }, copyWith('animation.onnx'))).rejects.toThrow(
      /animation.onnx does not match agent.json/,
    );
    await expect(loadTiny({}, join(tinyDir, 'nope'))).rejects.toThrow(/cannot read/);
  });
});

describe('the fused step model', () => {
  it('is the one model file read by default; the three are read only with fused: false', async () => {
    const asked: string[] = [];
    const read = directoryReader(tinyDir);
    const counting: ModelReader = (file) => {
      asked.push(file);
      return read(file);
    };
    await AgentPool.load(counting, rig);
    expect(asked).toEqual(['agent.json', 'step.onnx']);
    asked.length = 0;
    const three = await loadModels(counting, rig, { fused: false });
    expect(asked).toEqual(['agent.json', 'portrayal.onnx', 'behaviour.onnx', 'animation.onnx']);
    expect(three.step).toBeNull();
  });
  it('runs the three files only on models loaded with them', async () => {
    const fusedOnly = await loadModels(directoryReader(tinyDir), rig);
    const gesture = { type: 'wave', arm: 'left', exaggeration: 0.5 } as const;
    const style = new Float32Array(fusedOnly.manifest.sizes.style);
    await expect(
      portrayBatch(fusedOnly, rig, [{ gesture, frames: 3, style }], { fused: false }),
    ).rejects.toThrow(/loaded as the fused step model alone: load them with \{ fused: false \}/);
  });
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
