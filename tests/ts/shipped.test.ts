/**
 * The shipped agent in public/models/, run in Node through onnxruntime-web over the procedural
 * held-out clips: a regression test against the numbers its manifest records, the parity
 * vectors its export wrote, and the aim correction of its points.
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { AgentPool, loadModels, portrayBatch } from '../../src/agent/index.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { clipPoses, type Clip } from '../../src/data/clip.ts';
import { proceduralDataset } from '../../src/data/dataset.ts';
import { evaluateClips, meansByType } from '../../src/eval/evaluateClips.ts';
import { fingerErrorDeg } from '../../src/metrics/index.ts';
import { canonicalRig as rig, type Gesture } from '../../src/rig/index.ts';
import { repoRoot } from './helpers.ts';
import { worstParityDiff } from './tinyAgent.ts';

const models = join(repoRoot, 'public/models');
const manifest = JSON.parse(readFileSync(join(models, 'agent.json'), 'utf8'));
const recorded = manifest.evaluation?.test as
  | Record<string, { score: number; smoothness: number; pointing_error_deg_median?: number }>
  | undefined;
const parityFile = join(repoRoot, 'tests/fixtures/shipped-parity.json');

describe('the shipped agent', () => {
  it('records where it came from', () => {
    expect(manifest.training.command).toMatch(/rlanimate\.train/);
    expect(manifest.training.sampleEpisodes).toBeLessThanOrEqual(200);
    expect(manifest.training.source).toBeTruthy();
    expect(recorded?.both).toBeDefined();
  });

  it('reproduces its export parity vectors (onnxruntime-web vs torch, 100 steps, 1e-4)', async () => {
    expect(existsSync(parityFile)).toBe(true);
    const parity = JSON.parse(readFileSync(parityFile, 'utf8'));
    const pool = await AgentPool.load(directoryReader(models), rig);
    expect(await worstParityDiff(pool, parity)).toBeLessThan(1e-4);
  });

  it('scores no more than 0.1 below its recorded numbers on the procedural held-out clips, and points no more than 0.5 degrees worse', async () => {
    const clips = proceduralDataset(rig, manifest.training.datasetSeed ?? 1).test;
    const pool = await AgentPool.load(directoryReader(models), rig, { size: clips.length });
    const means = meansByType(await evaluateClips(pool, rig, clips));
    for (const kind of ['wave', 'point', 'both']) {
      expect(means[kind].score, `${kind} score`).toBeGreaterThanOrEqual(
        recorded![kind].score - 0.1,
      );
      expect(means[kind].smoothness, `${kind} smoothness`).toBeGreaterThanOrEqual(
        recorded![kind].smoothness - 0.1,
      );
    }
    expect(recorded!.point.pointing_error_deg_median).toBeDefined();
    expect(means.point.pointingErrorDegMedian, 'median pointing error').toBeLessThanOrEqual(
      recorded!.point.pointing_error_deg_median! + 0.5,
    );
  }, 60_000);

  it('with aim correction, points the visible finger within 2 degrees at the apex of every held-out point', async () => {
    const clips = proceduralDataset(rig, manifest.training.datasetSeed ?? 1).test.filter(
      (c) => c.label.type === 'point',
    );
    const loaded = await loadModels(directoryReader(models), rig);
    const style = loaded.manifest.styles.find(
      (s) => s.name === loaded.manifest.defaultStyles.point,
    )!;
    const run = async (aimCorrection: boolean) => {
      const requests = clips.map((clip) => ({
        gesture: clipGesture(clip),
        frames: clip.rotations.length,
        style: style.vector,
        startPose: clipPoses(rig, clip)[0],
      }));
      const shown = await portrayBatch(loaded, rig, requests, { poses: false, aimCorrection });
      return shown.map((p, i) => {
        const l = clips[i].label as { target: number[]; arm: 'left' | 'right' };
        return fingerErrorDeg(p.positions, p.tips, l.target, l.arm);
      });
    };
    const learned = await run(false),
      corrected = await run(true);
    console.log(
      `apex finger error (deg), learned: ${learned.map((v) => v.toFixed(1)).join(' ')}; corrected: ${corrected.map((v) => v.toFixed(2)).join(' ')}`,
    );
    expect(Math.max(...corrected)).toBeLessThan(2);
    // The correction only turns an arm that already points near the target.
    expect(Math.max(...learned)).toBeGreaterThan(Math.max(...corrected));
  }, 60_000);
});

function clipGesture(clip: Clip): Gesture {
  const l = clip.label;
  return l.type === 'point'
    ? { type: 'point', target: l.target, arm: l.arm }
    : { type: 'wave', exaggeration: l.exaggeration, arm: l.arm };
}
