/** The batch portrayer and the style fit, on the tiny fixture agent. */
import { describe, expect, it } from 'vitest';
import { fitStyle } from '../../src/agent/fitStyle.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import {
  portrayBatch,
  portrayPositions,
  type PortrayalRequest,
} from '../../src/agent/batchPortrayer.ts';
import { loadModels } from '../../src/agent/sessions.ts';
import { makeClip, type Clip } from '../../src/data/clip.ts';
import { score } from '../../src/metrics/metrics.ts';
import { canonicalRig as rig, describeLocalPose, fkRig } from '../../src/rig/index.ts';
import { idleStance, loadTiny, tinyDir } from './tinyAgent.ts';

const models = (batch?: number) => loadModels(directoryReader(tinyDir), rig, { batch });
const maxDiff = (a: ArrayLike<number>, b: ArrayLike<number>) =>
  Math.max(...Array.from(a, (v, k) => Math.abs(v - b[k])));
const styleB = [0.0178971, -0.2128694]; // tiny-point-b in agent.json

const requests: PortrayalRequest[] = [
  { gesture: { type: 'point', target: [0.6, 0.5, 1.8], arm: 'left' }, frames: 12, style: styleB },
  {
    gesture: { type: 'wave', exaggeration: 0.8, arm: 'right' },
    frames: 20,
    style: [-0.05, 0.1],
    startPose: idleStance(),
  },
  { gesture: { type: 'point', target: [-0.9, 1.1, 1.2], arm: 'right' }, frames: 7, style: [0, 0] },
];

describe('portrayBatch', () => {
  it('shows what the pool shows for the same gesture, style and start', async () => {
    const pool = await loadTiny();
    const agent = pool.agents[0];
    agent.point({ target: [0.6, 0.5, 1.8], arm: 'left', frames: 12, style: 'tiny-point-b' });
    const shown: Float64Array[] = [];
    while (agent.busy) {
      await pool.step();
      shown.push(Float64Array.from(agent.pose));
    }
    const [p] = await portrayBatch(await models(), rig, [requests[0]]);
    expect(p.poses).toHaveLength(12);
    p.poses.forEach((pose, t) => expect(maxDiff(pose, shown[t])).toBeLessThan(1e-6));
  });

  it('gives each request of a mixed batch what it gives alone, with positions and fingertips of its poses', async () => {
    const together = await portrayBatch(await models(), rig, requests);
    for (const [i, r] of requests.entries()) {
      const [alone] = await portrayBatch(await models(), rig, [r]);
      const p = together[i];
      expect(p.poses).toHaveLength(r.frames);
      expect(p.positions.frames).toBe(r.frames);
      expect(maxDiff(p.positions.data, alone.positions.data)).toBeLessThan(1e-6);
      p.poses.forEach((pose, t) => {
        const d = describeLocalPose(rig, pose);
        expect(maxDiff(p.positions.data.subarray(t * 30, t * 30 + 30), d.slice(12))).toBeLessThan(
          1e-12,
        );
        const fk = fkRig(rig, pose).positions;
        const tips = ['LeftHandIndex4', 'RightHandIndex4'].flatMap((n) =>
          Array.from(fk.subarray(rig.index(n) * 3, rig.index(n) * 3 + 3)),
        );
        expect(maxDiff(p.tips.data.subarray(t * 6, t * 6 + 6), tips)).toBeLessThan(1e-12);
      });
    }
    // The start pose's joints outside the action stay: the idle's bent knee.
    const knee = rig.index('LeftLeg') * 4;
    expect(
      maxDiff(together[1].poses[5].subarray(knee, knee + 4), idleStance().subarray(knee, knee + 4)),
    ).toBe(0);
  });

  it('splits the requests into batches of the models’ fixed size', async () => {
    const free = await portrayBatch(await models(), rig, requests, { poses: false });
    const fixed = await portrayBatch(await models(2), rig, requests, { poses: false });
    fixed.forEach((p, i) => {
      expect(p.poses).toEqual([]);
      expect(maxDiff(p.positions.data, free[i].positions.data)).toBeLessThan(1e-6);
    });
  });

  it('portrayPositions gives the same metric joints without the display layers', async () => {
    const m = await models();
    const shown = await portrayBatch(m, rig, requests, { poses: false });
    const positions = await portrayPositions(m, rig, requests);
    positions.forEach((p, i) => expect(maxDiff(p.data, shown[i].positions.data)).toBe(0));
  });

  it.each([
    [
      { ...requests[0], style: [0.1] },
      /request 1: the style has 1 numbers, but the agent's styles have 2/,
    ],
    [{ ...requests[0], frames: 0 }, /request 1: frames must be an integer from 1 to 3000, not 0/],
    [
      { ...requests[0], startPose: [1, 0, 0, 0] },
      /request 1: startPose must be a local pose of 67 rotations/,
    ],
    [
      { ...requests[1], gesture: { type: 'wave', exaggeration: -1, arm: 'left' } },
      /request 1: exaggeration must be a number in \[0, 1\], not -1/,
    ],
  ] as [PortrayalRequest, RegExp][])(
    'refuses a bad request by its index: %#',
    async (bad, message) => {
      await expect(portrayBatch(await models(), rig, [requests[0], bad])).rejects.toThrow(message);
    },
  );
});

describe('fitStyle', () => {
  /** A clip the tiny agent portrays in a style off its table, from the rest pose. */
  async function clipInStyle(style: number[]): Promise<Clip> {
    const gesture = { type: 'point' as const, target: [0.5, 0.7, 1.6], arm: 'left' as const };
    const [p] = await portrayBatch(await models(), rig, [{ gesture, frames: 40, style }]);
    return makeClip(
      rig,
      'off-table',
      p.poses,
      { ...gesture, target: [0.5, 0.7, 1.6], frames: 40 },
      {
        source: 'test',
        sha256: null,
        importer: 'agent',
        style: 'off-table',
        styleGroup: 'off-table',
      },
    );
  }

  it('starts from the known style that scores best and refines it, the same for the same seed', async () => {
    const clip = await clipInStyle([0.6, 0.35]);
    const m = await models();
    const fit = await fitStyle(m, rig, clip, { seed: 7 });
    expect(Object.keys(fit.scores).sort()).toEqual(['tiny-point-a', 'tiny-point-b']);
    const best = Math.max(...Object.values(fit.scores));
    expect(fit.scores[fit.nearest]).toBe(best);
    expect(fit.score).toBeGreaterThan(best);
    expect(fit.vector).toHaveLength(2);
    // The score is the fitted vector's own: portrayed again, it scores the same.
    const [again] = await portrayBatch(m, rig, [
      {
        gesture: { type: 'point', target: [0.5, 0.7, 1.6], arm: 'left' },
        frames: 40,
        style: fit.vector,
        startPose: describeStart(clip),
      },
    ]);
    const reference = positionsOf(clip);
    expect(score(again.positions, reference)).toBeCloseTo(fit.score, 5); // another batch: float32 rounding
    expect(await fitStyle(m, rig, clip, { seed: 7 })).toEqual(fit);
    expect((await fitStyle(m, rig, clip, { seed: 8 })).vector).not.toEqual(fit.vector);
  });

  it('reports its progress after each round and waits for what the report returns', async () => {
    const clip = await clipInStyle([0.6, 0.35]);
    const m = await models();
    const seen: string[] = [];
    const fit = await fitStyle(m, rig, clip, {
      seed: 7,
      generations: 2,
      onProgress: async (done, total) => {
        seen.push(`${done}/${total}`);
        await new Promise((r) => setTimeout(r, 5));
        seen.push(`after ${done}`);
      },
    });
    expect(seen).toEqual(['1/3', 'after 1', '2/3', 'after 2', '3/3', 'after 3']);
    expect(fit).toEqual(await fitStyle(m, rig, clip, { seed: 7, generations: 2 }));
  });

  it('refuses a clip whose type has no known style, and a bad search size', async () => {
    const clip = await clipInStyle([0, 0]);
    const m = await models();
    await expect(
      fitStyle(m, rig, clip, { styles: [{ name: 'w', type: 'wave', vector: [0, 0] }] }),
    ).rejects.toThrow('fitStyle: the agent has no point style to start from');
    await expect(fitStyle(m, rig, clip, { elite: 40 })).rejects.toThrow(
      'fitStyle: elite (40) cannot exceed candidates (32)',
    );
  });
});

function describeStart(clip: Clip): number[] {
  return clip.rotations[0].flat();
}

function positionsOf(clip: Clip) {
  const data = new Float64Array(clip.rotations.length * 30);
  clip.rotations.forEach((frame, t) =>
    data.set(describeLocalPose(rig, frame.flat()).slice(12), t * 30),
  );
  return { frames: clip.rotations.length, data };
}
