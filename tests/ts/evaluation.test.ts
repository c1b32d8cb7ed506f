/**
 * The evaluation of `rlanimate eval`: the style the agent portrays a clip in, the portrayals made,
 * and the means; the agent's own portrayals on the tiny fixture agent (structure and determinism
 * only: its numbers mean nothing); and the whole command on the dataset built from
 * ../shared/mixamo.
 */
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { loadModels } from '../../src/agent/sessions.ts';
import { proceduralPoint, proceduralWave } from '../../src/data/procedural/generate.ts';
import { modelPortrayer, type AgentPortrayer } from '../../src/eval/agentPortrayer.ts';
import { clipMotion, posesOf } from '../../src/eval/clipPosesCache.ts';
import { evaluate, PORTRAYALS } from '../../src/eval/evaluation.ts';
import { motionOfPoses } from '../../src/eval/motion.ts';
import { median, meansOf } from '../../src/eval/summary.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { ahead, named } from './evalClips.ts';
import { cli } from '../support/cliRun.ts';
import { repoRoot } from '../support/helpers.ts';
import { clipsMissing, mixamoDataset } from '../support/mixamoData.ts';
import { describeNeeding } from '../support/skips.ts';

/** An agent that holds the clip's first frame, whatever the style; the fit returns a fixed vector. */
function holdingAgent(takesStyle = true): AgentPortrayer & { asked: number[][] } {
  const asked: number[][] = [];
  return {
    asked,
    takesStyle,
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
  it('fits no style for an agent without a style input', async () => {
    const agent = holdingAgent(false);
    const out = await evaluate({
      rig,
      clips: [seen, heldOut, wave],
      training: [seen, trainOther],
      agent,
      baselines: false,
    });
    expect(out.perClip.map((c) => Object.keys(c.results))).toEqual([
      ['agent'],
      ['agent'],
      ['agent'],
    ]);
    expect(agent.asked).toHaveLength(3);
    expect(out.portrayals).toEqual(['agent']);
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

describeNeeding(clipsMissing, 'eval on the Mixamo dataset (../shared/mixamo)', () => {
  it('--baselines --json gives every portrayal for every test clip, in finite numbers', async () => {
    const data = mixamoDataset();
    const tiny = join(repoRoot, 'tests/fixtures/agent-tiny');
    const r = await cli('eval', '--models', tiny, '--clips', data, '--baselines', '--json');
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
});
