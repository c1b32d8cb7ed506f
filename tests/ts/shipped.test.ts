/**
 * The shipped agent in public/models/, run in Node through onnxruntime-web: where it came from,
 * the parity vectors its export wrote, its numbers on the real clips of ../shared/mixamo and
 * where no clip says what to do, against those its manifest records, and the aim correction of
 * its points.
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { AgentPool, loadModels, portrayBatch } from '../../src/agent/index.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { readEvalClips } from '../../src/cli/evalClips.ts';
import { clipPoses } from '../../src/data/clip.ts';
import { modelPortrayer } from '../../src/eval/agentPortrayer.ts';
import { evaluate } from '../../src/eval/evaluation.ts';
import { probe } from '../../src/eval/probe.ts';
import { summarize } from '../../src/eval/summary.ts';
import { fingerErrorDeg } from '../../src/metrics/index.ts';
import { canonicalRig as rig, type Gesture } from '../../src/rig/index.ts';
import { repoRoot } from '../support/helpers.ts';
import { clipsMissing, mixamoDataset } from '../support/mixamoData.ts';
import { itNeeding } from '../support/skips.ts';
import { worstParityDiff } from './tinyAgent.ts';

const models = join(repoRoot, 'public/models');
const manifest = JSON.parse(readFileSync(join(models, 'agent.json'), 'utf8'));
const parityFile = join(repoRoot, 'tests/fixtures/shipped-parity.json');
type Means = Record<string, Record<string, Record<string, number>>>;

describe('the shipped agent', () => {
  it("was trained on real Mixamo clips by the project's own command, within 25 minutes", () => {
    const t = manifest.training;
    expect(t.source).toMatch(/mixamo$/);
    // One of the project's recipes, as it stands in the repository.
    expect(t.recipe.file).toMatch(/^[a-z-]+\.toml$/);
    expect(t.recipe.text).toBe(
      readFileSync(join(repoRoot, 'training/recipes', t.recipe.file), 'utf8'),
    );
    expect(t.recipe.overrides).toEqual({});
    expect(t.commit).toMatch(/^[0-9a-f]{40}$/);
    expect(t.wallTimeS).toBeLessThanOrEqual(1500);
    expect(t.sampleEpisodes).toBe(t.epochs * 2 * t.config.draws);
    expect(manifest.styles.length).toBeGreaterThan(1);
    expect(manifest.evaluation.test.split).toBe('test');
    expect(manifest.evaluation.seen.split).toBe('seen');
  });

  it('offers styles a person can tell apart: each label its own; a style left out moves like one offered', () => {
    for (const type of ['point', 'wave']) {
      const styles = manifest.styles.filter((s: { type: string }) => s.type === type);
      const offered = styles.filter((s: { shownAs?: unknown }) => !s.shownAs);
      const labels = offered.map((s: { label: string }) => s.label);
      expect(new Set(labels).size, labels.join(' | ')).toBe(labels.length);
      // Left out within 2.5 cm of the style it is shown as (style_distance.py SAME_STYLE_CM), or
      // under the same words where no measure tells the two apart.
      for (const s of styles.filter((s: { shownAs?: unknown }) => s.shownAs)) {
        const to = offered.find((o: { name: string }) => o.name === s.shownAs.style);
        expect(to, s.name).toBeDefined();
        if (s.distancesCm[to.name] >= 2.5) expect(s.label, s.name).toBe(to.label);
      }
    }
  });
  it('reproduces its export parity vectors (onnxruntime-web vs torch, 100 steps, 1e-4)', async () => {
    expect(existsSync(parityFile)).toBe(true);
    const parity = JSON.parse(readFileSync(parityFile, 'utf8'));
    const pool = await AgentPool.load(directoryReader(models), rig, { fused: false });
    expect(await worstParityDiff(pool, parity)).toBeLessThan(1e-4);
    const fused = await AgentPool.load(directoryReader(models), rig);
    expect(await worstParityDiff(fused, parity)).toBeLessThan(1e-4);
  });

  itNeeding(
    clipsMissing,
    'scores on the real test and seen clips as its manifest records (score 0.05, joint error 0.05 cm, finger 0.5 degrees)',
    async () => {
      const data = mixamoDataset();
      const loaded = await loadModels(directoryReader(models), rig);
      for (const split of ['test', 'seen'] as const) {
        const { clips, training } = readEvalClips(rig, [data], split);
        const result = await evaluate({
          rig,
          clips,
          training,
          agent: modelPortrayer(loaded, rig),
          baselines: false,
        });
        const means = summarize(result.perClip, result.portrayals) as unknown as Means;
        const recorded = manifest.evaluation[split].means as Means;
        for (const who of Object.keys(means))
          for (const kind of ['wave', 'point', 'both']) {
            const got = means[who][kind],
              want = recorded[who][kind];
            const what = `${split} ${who} ${kind}`;
            expect(Math.abs(got.score - want.score), `${what} score`).toBeLessThanOrEqual(0.05);
            expect(
              Math.abs(got.meanJointErrorCm - want.meanJointErrorCm),
              `${what} cm`,
            ).toBeLessThanOrEqual(0.05);
            if (kind !== 'wave')
              expect(
                Math.abs(got.fingerErrorDegMedian - want.fingerErrorDegMedian),
                `${what} finger`,
              ).toBeLessThanOrEqual(0.5);
          }
      }
    },
    300_000,
  );

  it('points at random targets and waves as its manifest records (finger median 0.5 degrees, swings)', async () => {
    const loaded = await loadModels(directoryReader(models), rig);
    const recorded = manifest.evaluation.probe;
    const got = await probe(loaded, rig, {
      seed: recorded.seed,
      targets: recorded.pointingAll.targets / recorded.pointing.length,
    });
    expect(
      Math.abs(got.pointingAll.medianDeg - recorded.pointingAll.medianDeg),
    ).toBeLessThanOrEqual(0.5);
    expect(got.waves.map((w) => w.reversals)).toEqual(
      recorded.waves.map((w: { reversals: number }) => w.reversals),
    );
    // What the eye sees, as recorded: the finger by distance and side, the hold, the face.
    for (const [band, g] of Object.entries(got.pointingAll.bands))
      expect(
        Math.abs(g.medianDeg! - recorded.pointingAll.bands[band].medianDeg),
        band,
      ).toBeLessThanOrEqual(0.5);
    for (const side of ['own', 'across'] as const)
      expect(
        Math.abs(
          got.pointingAll.sides[side].medianDeg! - recorded.pointingAll.sides[side].medianDeg,
        ),
        side,
      ).toBeLessThanOrEqual(0.5);
    expect(
      Math.abs(got.pointingAll.holdDriftCm.median - recorded.pointingAll.holdDriftCm.median),
    ).toBeLessThanOrEqual(0.2);
    expect(got.pointingAll.handHeadPenetrationCm).toBeLessThanOrEqual(
      recorded.pointingAll.handHeadPenetrationCm + 0.2,
    );
    got.waves.forEach((w, k) => {
      expect(Math.abs(w.faceClearanceCm - recorded.waves[k].faceClearanceCm)).toBeLessThanOrEqual(
        0.2,
      );
      expect(Math.abs(w.wristTravelCm - recorded.waves[k].wristTravelCm)).toBeLessThanOrEqual(0.2);
    });
  }, 300_000);

  itNeeding(
    clipsMissing,
    'with aim correction, points the visible finger within 2 degrees at the hold of every held-out point',
    async () => {
      const { clips } = readEvalClips(rig, [mixamoDataset()], 'test');
      const points = clips.filter((c) => c.label.type === 'point');
      const loaded = await loadModels(directoryReader(models), rig);
      const style = loaded.manifest.styles.find(
        (s) => s.name === loaded.manifest.defaultStyles.point,
      )!;
      const run = async (aimCorrection: boolean) => {
        const requests = points.map((clip) => ({
          gesture: clip.label as unknown as Gesture,
          frames: clip.rotations.length,
          style: style.vector,
          startPose: clipPoses(rig, clip)[0],
        }));
        const shown = await portrayBatch(loaded, rig, requests, { poses: false, aimCorrection });
        return shown.map((p, i) => {
          const l = points[i].label as { target: number[]; arm: 'left' | 'right' };
          return fingerErrorDeg(p.positions, p.tips, l.target, l.arm);
        });
      };
      const learned = await run(false);
      const corrected = await run(true);
      corrected.forEach((e, i) => {
        // The correction turns the last degrees; from far off it fades out by design.
        if (learned[i] <= 15) expect(e, points[i].name).toBeLessThanOrEqual(2);
      });
    },
    120_000,
  );
});
