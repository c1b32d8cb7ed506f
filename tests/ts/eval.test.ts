/**
 * `rlanimate eval`'s parts on constructed clips with known answers: the nearest training clip by
 * objective, resampling, each baseline, the style the agent portrays a clip in, and the means;
 * the agent's own portrayals on the tiny fixture agent (structure and determinism only: its
 * numbers mean nothing); and the whole command on the dataset built from ../shared/mixamo.
 */
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { loadModels } from '../../src/agent/sessions.ts';
import { makeClip, type Clip } from '../../src/data/clip.ts';
import { proceduralPoint, proceduralWave } from '../../src/data/procedural/generate.ts';
import { rescaleWave } from '../../src/import/augment.ts';
import { modelPortrayer, type AgentPortrayer } from '../../src/eval/agentPortrayer.ts';
import {
  bestClipBaseline,
  firstFrameBaseline,
  nearestClipBaseline,
  proceduralBaseline,
  reaimedBaseline,
} from '../../src/eval/baselines.ts';
import { clipMotion, posesOf } from '../../src/eval/clipPosesCache.ts';
import { evaluate, PORTRAYALS } from '../../src/eval/evaluation.ts';
import { motionOfPoses } from '../../src/eval/motion.ts';
import { nearestByObjective, withMirrors } from '../../src/eval/nearest.ts';
import { measurePortrayal } from '../../src/eval/portrayalMetrics.ts';
import { resamplePoses } from '../../src/eval/resample.ts';
import { median, meansOf } from '../../src/eval/summary.ts';
import { rescaleToExaggeration } from '../../src/eval/waveRescale.ts';
import type { Arm } from '../../src/rig/objective.ts';
import { shoulderRestPosition } from '../../src/rig/objective.ts';
import { setDelta } from '../../src/rig/pose.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { repoRoot } from './helpers.ts';

const DEG = Math.PI / 180;

/** A target 2 m from the arm's shoulder, `azimuth` degrees towards +X from straight ahead. */
function ahead(arm: Arm, azimuth: number, elevation = 0): [number, number, number] {
  const s = shoulderRestPosition(rig, arm);
  const a = azimuth * DEG,
    e = elevation * DEG;
  return [
    s[0] + 2 * Math.sin(a) * Math.cos(e),
    s[1] + 2 * Math.sin(e),
    s[2] + 2 * Math.cos(a) * Math.cos(e),
  ];
}

const named = (clip: Clip, name: string, source = `test:${name}`): Clip => ({
  ...clip,
  name,
  provenance: { ...clip.provenance, source, style: name, styleGroup: name },
});

/** A clip that holds one pose: the apex of a point, for `frames` frames. */
function stillClip(frames: number): Clip {
  const point = proceduralPoint(rig, 4, 0, 'left', ahead('left', 20));
  const pose = posesOf(rig, point)[40];
  return named(
    makeClip(
      rig,
      'still',
      Array.from({ length: frames }, () => pose),
      point.label,
      point.provenance,
    ),
    'still',
  );
}

describe('the nearest training clip by objective', () => {
  const reference = named(proceduralPoint(rig, 2, 0, 'left', ahead('left', 0)), 'reference');
  const left10 = named(proceduralPoint(rig, 2, 1, 'left', ahead('left', 10)), 'left10');
  const left30 = named(proceduralPoint(rig, 2, 2, 'left', ahead('left', -30)), 'left30');
  // A right-arm point whose mirror image points 5 degrees off the reference's direction.
  const mirrored5 = ahead('left', 5);
  const right5 = named(
    proceduralPoint(rig, 2, 3, 'right', [-mirrored5[0], mirrored5[1], mirrored5[2]]),
    'right5',
  );
  const wave = named(proceduralWave(rig, 2, 4, 'left', 0.5), 'wave');
  // The reference's own motion under another name: never a candidate for it.
  const itself = { ...reference, name: 'itself' };
  const training = [left30, itself, wave, right5, left10];

  it('takes the smallest angle between pointing directions, of the same arm and gesture', () => {
    expect(nearestByObjective(rig, reference, training)?.name).toBe('left10');
  });
  it("counts the training clips' mirror images as candidates", () => {
    expect(nearestByObjective(rig, reference, withMirrors(rig, training))?.name).toBe(
      'right5 (mirror)',
    );
  });
  it('takes the nearest exaggeration for a wave', () => {
    const waves = [0.2, 0.5, 0.9].map((e, k) =>
      named(proceduralWave(rig, 3, k, 'right', e), `e${e}`),
    );
    const clip = named(proceduralWave(rig, 3, 9, 'right', 0.62), 'clip');
    expect(nearestByObjective(rig, clip, waves)?.name).toBe('e0.5');
    expect(nearestByObjective(rig, { ...clip, label: { ...clip.label, arm: 'left' } }, waves)).toBe(
      null,
    );
  });
});

describe('resampling in time', () => {
  it('slerps each joint between the frames around the new time', () => {
    const j = rig.index('LeftForeArm');
    const pose = (angle: number) => {
      const p = Float64Array.from(rig.neutral);
      setDelta(rig, p, j, [0, 0, angle]);
      return p;
    };
    const out = resamplePoses([pose(0), pose(Math.PI / 2)], 5);
    expect(out).toHaveLength(5);
    const expected = pose(Math.PI / 8); // frame 1 of 5 lies a quarter of the way
    for (let c = 0; c < 4; c++) expect(out[1][j * 4 + c]).toBeCloseTo(expected[j * 4 + c], 12);
    for (let c = 0; c < 4; c++)
      expect(out[4][j * 4 + c]).toBeCloseTo(pose(Math.PI / 2)[j * 4 + c], 12);
  });
  it('leaves a motion at its own length as it is', () => {
    const clip = proceduralPoint(rig, 4, 1, 'right', ahead('right', -20));
    const poses = posesOf(rig, clip);
    const same = resamplePoses(poses, poses.length);
    let worst = 0;
    same.forEach((p, t) =>
      p.forEach((v, k) => (worst = Math.max(worst, Math.abs(v - poses[t][k])))),
    );
    expect(worst).toBeLessThan(1e-12);
  });
});

describe('the baselines', () => {
  it('"first frame held" of a clip that never moves scores 100 on every metric', () => {
    const clip = stillClip(30);
    const m = measurePortrayal(
      rig,
      firstFrameBaseline(rig, clip, 30).motion,
      clipMotion(rig, clip),
      clip.label,
    );
    expect([m.score, m.scoreWithoutPenalty, m.smoothness]).toEqual([100, 100, 100]);
    expect(m.meanJointErrorCm).toBe(0);
    expect(m.maxJointStep.stepM).toBe(0);
    expect(m.jerk).toBeCloseTo(0, 9); // third differences of equal numbers round to about 1e-12
  });
  it('"first frame held" of a moving clip scores below 100', () => {
    const clip = proceduralPoint(rig, 4, 2, 'left', ahead('left', 30, 20));
    const frames = clip.rotations.length;
    const m = measurePortrayal(
      rig,
      firstFrameBaseline(rig, clip, frames).motion,
      clipMotion(rig, clip),
      clip.label,
    );
    expect(m.score).toBeLessThan(95);
    expect(m.maxJointStep.stepM).toBe(0);
  });
  it("the ceiling picks the training clip identical to the reference, whatever that one's label", () => {
    const reference = named(proceduralPoint(rig, 5, 0, 'left', ahead('left', 40)), 'reference');
    // The same motion under another name, source and a far-off target: nearest by objective never.
    const label = { type: 'point', arm: 'left', target: ahead('left', -60), frames: 0 } as const;
    const copy = named(
      { ...reference, label: { ...label, frames: reference.label.frames } },
      'copy',
    );
    const others = [10, 35, 45].map((az, k) =>
      named(proceduralPoint(rig, 5, k + 1, 'left', ahead('left', az)), `az${az}`),
    );
    const pool = [...others.slice(0, 2), copy, others[2]];
    const best = bestClipBaseline(rig, reference, pool, clipMotion(rig, reference))!;
    expect(best.source).toBe('copy');
    const m = measurePortrayal(rig, best.motion, clipMotion(rig, reference), reference.label);
    expect(m.score).toBeCloseTo(100, 9);
    expect(nearestByObjective(rig, reference, pool)?.name).toBe('az35');
  });
  it("the nearest training clip is resampled to the clip's length, first and last frames kept", () => {
    const clip = proceduralPoint(rig, 6, 0, 'left', ahead('left', 0));
    const other = proceduralPoint(rig, 6, 1, 'left', ahead('left', 5));
    const frames = clip.rotations.length + 17;
    const { motion, source } = nearestClipBaseline(rig, other, frames);
    expect(source).toBe(other.name);
    expect(motion.positions.frames).toBe(frames);
    const own = clipMotion(rig, other).positions;
    const last = (x: typeof own) => x.data.subarray((x.frames - 1) * 30, x.frames * 30);
    for (let k = 0; k < 30; k++) {
      expect(motion.positions.data[k]).toBeCloseTo(own.data[k], 9);
      expect(last(motion.positions)[k]).toBeCloseTo(last(own)[k], 9);
    }
  });
  it("re-aiming the nearest clip turns its finger onto the clip's target", () => {
    const clip = proceduralPoint(rig, 7, 0, 'right', ahead('right', -10, 15));
    const near = proceduralPoint(rig, 7, 1, 'right', ahead('right', -35, 0));
    const frames = clip.rotations.length;
    const ref = clipMotion(rig, clip);
    const plain = measurePortrayal(
      rig,
      nearestClipBaseline(rig, near, frames).motion,
      ref,
      clip.label,
    );
    const aimed = measurePortrayal(
      rig,
      reaimedBaseline(rig, clip, near, frames).motion,
      ref,
      clip.label,
    );
    expect(plain.fingerErrorDeg!).toBeGreaterThan(15);
    expect(aimed.fingerErrorDeg!).toBeLessThan(3);
  });
  it("a wave on the importer's scale is re-scaled to the exaggeration asked for", () => {
    const wave = rescaleWave(rig, proceduralWave(rig, 8, 0, 'left', 0.5), 1, 'base');
    const wider = rescaleWave(rig, wave, 1.3, 'wider');
    const want = wider.label.type === 'wave' ? wider.label.exaggeration : NaN;
    const base = wave.label.type === 'wave' ? wave.label.exaggeration : NaN;
    expect(want - base).toBeGreaterThan(0.05);
    const got = rescaleToExaggeration(rig, wave, want, 'found');
    expect(got.label.type === 'wave' && got.label.exaggeration).toBeCloseTo(want, 2);
  });
  it('a procedural wave (no importer scale) is the nearest wave as it is', () => {
    const clip = proceduralWave(rig, 8, 1, 'left', 0.9);
    const near = proceduralWave(rig, 8, 2, 'left', 0.4);
    const frames = clip.rotations.length;
    const a = reaimedBaseline(rig, clip, near, frames).motion.positions.data;
    const b = nearestClipBaseline(rig, near, frames).motion.positions.data;
    expect(Array.from(a)).toEqual(Array.from(b));
  });
  it("the procedural generator's clip for the objective is the generator's own (seed 1, clip 0)", () => {
    const target = ahead('right', 25, 10);
    const score = (clip: Clip) =>
      measurePortrayal(
        rig,
        proceduralBaseline(rig, clip, clip.rotations.length).motion,
        clipMotion(rig, clip),
        clip.label,
      ).score;
    expect(score(proceduralPoint(rig, 1, 0, 'right', target))).toBeCloseTo(100, 4);
    // Another clip of the generator, in another timing and style: the same objective, not the same motion.
    expect(score(proceduralPoint(rig, 1, 5, 'right', target))).toBeLessThan(99.9);
  });
});

/** An agent that holds the clip's first frame, whatever the style; the fit returns a fixed vector. */
function holdingAgent(): AgentPortrayer & { asked: number[][] } {
  const asked: number[][] = [];
  return {
    asked,
    styles: [
      { name: 'own-point', type: 'point', vector: [1, 0] },
      { name: 'other-point', type: 'point', vector: [0, 1] },
      { name: 'default-wave', type: 'wave', vector: [2, 2] },
    ],
    defaultStyles: { point: 'own-point', wave: 'default-wave' },
    async portray(requests) {
      return requests.map((r) => {
        asked.push(Array.from(r.style));
        const first = posesOf(rig, r.clip)[0];
        return motionOfPoses(
          rig,
          Array.from({ length: r.frames }, () => first),
        );
      });
    },
    async fitStyle() {
      return { vector: [0.5, 0.5], score: 42, nearest: 'other-point' };
    },
  };
}

describe('the evaluation', () => {
  const seen = named(proceduralPoint(rig, 9, 0, 'left', ahead('left', 0)), 'own-point');
  const trainOther = named(proceduralPoint(rig, 9, 1, 'left', ahead('left', 12)), 'other-point');
  const heldOut = named(proceduralPoint(rig, 9, 2, 'left', ahead('left', 10)), 'held-out');
  const wave = named(proceduralWave(rig, 9, 3, 'right', 0.3), 'unknown-wave');

  it('portrays a seen clip in its own style, another in the style of the training clip nearest it', async () => {
    const agent = holdingAgent();
    const out = await evaluate({
      rig,
      clips: [seen, heldOut, wave],
      training: [seen, trainOther],
      agent,
      baselines: false,
    });
    expect(out.perClip.map((c) => [c.style, c.styleFrom])).toEqual([
      ['own-point', 'own'],
      ['other-point', 'nearest'],
      ['default-wave', 'default'],
    ]);
    expect(out.perClip[1].nearest).toBe('other-point');
    // The fitted style only for the clips not of a training style, in the fitted vector.
    expect(out.perClip.map((c) => Object.keys(c.results))).toEqual([
      ['agent'],
      ['agent', 'agent, style fitted to the clip'],
      ['agent', 'agent, style fitted to the clip'],
    ]);
    expect(agent.asked).toEqual([
      [1, 0],
      [0, 1],
      [2, 2],
      [0.5, 0.5],
      [0.5, 0.5],
    ]);
    expect(out.perClip[1].results['agent, style fitted to the clip']).toMatchObject({
      style: 'other-point',
      fitScore: 42,
    });
    expect(out.portrayals).toEqual(['agent', 'agent, style fitted to the clip']);
  });
  it('with baselines, makes every portrayal where the clip has a candidate', async () => {
    const out = await evaluate({
      rig,
      clips: [heldOut, wave],
      training: [seen, trainOther],
      agent: holdingAgent(),
      baselines: true,
    });
    expect(out.portrayals).toEqual([...PORTRAYALS]);
    expect(Object.keys(out.perClip[0].results)).toEqual([...PORTRAYALS]);
    // No right-arm wave to take from: only the baselines that need no training clip.
    expect(Object.keys(out.perClip[1].results)).toEqual([
      'agent',
      'agent, style fitted to the clip',
      'procedural generator',
      'first frame held',
    ]);
    // This agent holds the first frame: its portrayal is that baseline's, number for number.
    const r = out.perClip[0].results;
    expect(r.agent!.score).toBe(r['first frame held']!.score);
    expect(r['nearest training clip']!.source).toBe('other-point');
  });
});

describe('the means', () => {
  it('takes means, the median finger error, the fewest reversals and the median amplitude ratio', () => {
    const row = (score: number, extra: object) =>
      ({
        score,
        scoreWithoutPenalty: score + 1,
        meanJointErrorCm: 2,
        smoothness: 90,
        jerk: 3,
        maxJointStep: { stepM: 0.1, frame: 1, joint: 'LeftHand' },
        torsoPenetration: { depthM: 0, frame: 0, arm: 'left', limb: 'hand' },
        ...extra,
      }) as const;
    const swings = (reversals: number, amplitudeDeg: number, ref: number) => ({
      swings: {
        reversals,
        amplitudeDeg,
        raisedFrames: 50,
        reference: { reversals: 6, amplitudeDeg: ref, raisedFrames: 50 },
      },
    });
    const points = [
      row(90, { fingerErrorDeg: 3 }),
      row(80, { fingerErrorDeg: 50 }),
      row(70, { fingerErrorDeg: 5 }),
    ];
    const m = meansOf(points);
    expect(m.score).toBeCloseTo(80, 12);
    expect(m.scoreWithoutPenalty).toBeCloseTo(81, 12);
    expect(m.fingerErrorDegMedian).toBe(5);
    expect(m.clips).toBe(3);
    expect(m.swingReversalsMin).toBeUndefined();
    const waves = meansOf([
      row(60, swings(6, 20, 40)),
      row(50, swings(2, 30, 30)),
      row(40, swings(4, 10, 0)),
    ]);
    expect(waves.swingReversalsMin).toBe(2);
    expect(waves.swingAmplitudeRatioMedian).toBeCloseTo(0.75, 12); // of 0.5 and 1: the still clip has none
    expect(median([4, 1, 3, 2])).toBe(2.5);
  });
});

describe('the agent on the tiny fixture agent', () => {
  const tiny = join(repoRoot, 'tests/fixtures/agent-tiny');
  const clips = [
    proceduralPoint(rig, 10, 0, 'left', ahead('left', 15, 10)),
    proceduralWave(rig, 10, 1, 'right', 0.7),
  ];
  it('portrays every clip from its first frame, the same twice, in the style of its nearest clip or the default', async () => {
    const models = await loadModels(directoryReader(tiny), rig);
    const run = () =>
      evaluate({ rig, clips, training: [], agent: modelPortrayer(models, rig), baselines: false });
    const [a, b] = [await run(), await run()];
    expect(a).toEqual(b);
    expect(a.portrayals).toEqual(['agent', 'agent, style fitted to the clip']);
    expect(a.perClip.map((c) => [c.style, c.styleFrom])).toEqual([
      [models.manifest.defaultStyles.point, 'default'],
      [models.manifest.defaultStyles.wave, 'default'],
    ]);
    const agent = a.perClip[0].results.agent!;
    for (const v of [agent.score, agent.smoothness, agent.jerk, agent.fingerErrorDeg!])
      expect(Number.isFinite(v)).toBe(true);
    expect(a.perClip[1].results.agent!.swings?.reference.reversals).toBeGreaterThanOrEqual(4);
    // The fitted portrayal is the one the fit scored: its score, measured again here, is the fit's.
    for (const c of a.perClip) {
      const fitted = c.results['agent, style fitted to the clip']!;
      expect(fitted.score).toBeCloseTo(fitted.fitScore!, 9);
      expect(fitted.score).toBeGreaterThanOrEqual(c.results.agent!.score - 1e-9);
    }
    // The portrayal starts where the clip does: its first frame's joints are the clip's, up to
    // the first step's move.
    const first = clipMotion(rig, clips[0]).positions.data.subarray(0, 30);
    const portrayed = (
      await modelPortrayer(models, rig).portray([{ clip: clips[0], frames: 20, style: [0, 0] }])
    )[0];
    let gap = 0;
    for (let k = 0; k < 30; k++)
      gap = Math.max(gap, Math.abs(portrayed.positions.data[k] - first[k]));
    expect(gap).toBeLessThan(0.1);
  }, 60_000);
});

const mixamo = join(repoRoot, '..', 'shared', 'mixamo');
const requireShared = process.env.RLANIMATE_REQUIRE_SHARED === '1';
const haveShared = existsSync(mixamo);
if (!haveShared && !requireShared) console.warn(`skipping eval on real clips: ${mixamo} not found`);

describe.skipIf(!haveShared && !requireShared)(
  'eval on the Mixamo dataset (../shared/mixamo)',
  () => {
    const cli = (...args: string[]) =>
      spawnSync('node', [join(repoRoot, 'bin/rlanimate.mjs'), ...args], { encoding: 'utf8' });
    it('--baselines --json gives every portrayal for every test clip, in finite numbers', () => {
      const data = join(mkdtempSync(join(tmpdir(), 'rlanimate-eval-')), 'mixamo');
      const built = cli('dataset', '--source', mixamo, '--out', data, '--no-contact-sheet');
      expect(built.status, built.stderr).toBe(0);
      const tiny = join(repoRoot, 'tests/fixtures/agent-tiny');
      const r = cli('eval', '--models', tiny, '--clips', data, '--baselines', '--json');
      expect(r.status, r.stderr).toBe(0);
      const out = JSON.parse(r.stdout);
      expect(out.split).toBe('test');
      expect(out.portrayals).toEqual([...PORTRAYALS]);
      expect(out.perClip).toHaveLength(10);
      const numbers = (x: unknown): number[] =>
        typeof x === 'number'
          ? [x]
          : x && typeof x === 'object'
            ? Object.values(x).flatMap(numbers)
            : [];
      for (const clip of out.perClip) {
        // No clip of the test split is of a training style: every portrayal, the fitted one too.
        expect(Object.keys(clip.results), clip.name).toEqual([...PORTRAYALS]);
        for (const r of Object.values(clip.results))
          expect(numbers(r).every(Number.isFinite), clip.name).toBe(true);
        // A wave's reference swings are the clip's, beside every portrayal alike.
        const references = Object.values(clip.results).map((r: any) =>
          JSON.stringify(r.swings?.reference),
        );
        expect(new Set(references).size).toBe(1);
        expect(references[0] === undefined).toBe(clip.type === 'point');
      }
      for (const p of PORTRAYALS)
        for (const b of ['wave', 'point', 'both'])
          expect(numbers(out.means[p][b]).every(Number.isFinite), `${p} ${b}`).toBe(true);
      expect(out.means['best training clip'].both.score).toBeGreaterThanOrEqual(
        out.means['nearest training clip'].both.score,
      );
    }, 600_000);
  },
);
