/**
 * The shipped agent's visible finger at the hold, with the aim correction as shipped and without
 * it, for targets in front of a shoulder: near ones (0.3, 0.5 and 0.7 m from it) and ones 1 to
 * 3 m away. In front the correction turns the last degrees onto the target. Near ones are out of
 * its reach: the models bring the hand to about the target, so the index base ends as far from
 * the shoulder as the target is, and a finger there cannot point at it by turning the upper arm
 * (the joint the correction turns); the learned finger then points more than AIM_NONE_DEG off,
 * and the correction fades out, by design, leaving the pose as the models made it.
 */
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadModels, portrayBatch, type AgentModels } from '../../src/agent/index.ts';
import { AIM_NONE_DEG } from '../../src/agent/aimCorrection.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { median } from '../../src/eval/summary.ts';
import { SIDE, INDEX, SHOULDER } from '../../src/metrics/joints.ts';
import { FRAME_SIZE, apexFrame, fingerErrorDeg } from '../../src/metrics/index.ts';
import { canonicalRig as rig, type Arm, type Gesture } from '../../src/rig/index.ts';
import { shoulderRestPosition } from '../../src/rig/objective.ts';
import { repoRoot } from '../support/helpers.ts';

const AZIMUTHS = [-40, 0, 40];
const ELEVATIONS = [-20, 10, 40];

interface Target {
  arm: Arm;
  distance: number;
  azimuth: number;
  elevation: number;
  target: [number, number, number];
}

/** Targets `distance` from each rest shoulder, azimuth positive away from the body's midline. */
function ring(distance: number): Target[] {
  const out: Target[] = [];
  for (const arm of ['left', 'right'] as const)
    for (const azimuth of AZIMUTHS)
      for (const elevation of ELEVATIONS) {
        const s = shoulderRestPosition(rig, arm);
        // +X is the character's left: a positive azimuth is outward for the left arm.
        const az = ((arm === 'left' ? azimuth : -azimuth) * Math.PI) / 180;
        const el = (elevation * Math.PI) / 180;
        out.push({
          arm,
          distance,
          azimuth,
          elevation,
          target: [
            s[0] + distance * Math.sin(az) * Math.cos(el),
            s[1] + distance * Math.sin(el),
            s[2] + distance * Math.cos(az) * Math.cos(el),
          ],
        });
      }
  return out;
}

interface Hold {
  learned: number;
  corrected: number;
  /** The index base's distance from the shoulder at the hold over the target's, learned pose. */
  reach: number;
}

describe('the shipped agent at near and far targets in front', () => {
  const near = [0.3, 0.5, 0.7].flatMap(ring);
  const front = [1, 2, 3].flatMap(ring);
  const targets = [...near, ...front];
  const holds = new Map<Target, Hold>();

  beforeAll(async () => {
    const models: AgentModels = await loadModels(
      directoryReader(join(repoRoot, 'public/models')),
      rig,
    );
    const m = models.manifest;
    const style = m.styles.find((s) => s.name === m.defaultStyles.point)!;
    const frames = Math.round(m.training.meanFrames?.point ?? 75);
    const requests = targets.map(({ arm, target }) => ({
      gesture: { type: 'point', arm, target } as Gesture,
      frames,
      style: style.vector,
    }));
    const [learned, corrected] = await Promise.all(
      [false, true].map((aimCorrection) =>
        portrayBatch(models, rig, requests, { poses: false, aimCorrection }),
      ),
    );
    targets.forEach((t, i) => {
      const x = learned[i].positions;
      const f = apexFrame(x, t.arm) * FRAME_SIZE;
      const at = (j: number) =>
        x.data.slice(f + (SIDE[t.arm] + j) * 3, f + (SIDE[t.arm] + j) * 3 + 3);
      const s = at(SHOULDER);
      const from = (p: ArrayLike<number>) => Math.hypot(p[0] - s[0], p[1] - s[1], p[2] - s[2]);
      holds.set(t, {
        learned: fingerErrorDeg(x, learned[i].tips, t.target, t.arm),
        corrected: fingerErrorDeg(corrected[i].positions, corrected[i].tips, t.target, t.arm),
        reach: from(at(INDEX)) / from(t.target),
      });
    });
    for (const t of targets) {
      const h = holds.get(t)!;
      console.log(
        `${t.distance} m ${t.arm.padEnd(5)} az ${String(t.azimuth).padStart(3)} el ${String(t.elevation).padStart(3)}: learned ${h.learned.toFixed(1).padStart(5)}, corrected ${h.corrected.toFixed(1).padStart(5)} degrees; index base at ${h.reach.toFixed(2)} of the target's distance`,
      );
    }
  }, 120_000);

  const at = (distances: number[]) =>
    targets.filter((t) => distances.includes(t.distance)).map((t) => holds.get(t)!);
  const summary = (what: string, hs: Hold[]) =>
    console.log(
      `${what} (${hs.length}): median learned ${median(hs.map((h) => h.learned)).toFixed(1)}, corrected ${median(hs.map((h) => h.corrected)).toFixed(1)} degrees; worst corrected ${Math.max(...hs.map((h) => h.corrected)).toFixed(1)}`,
    );

  it('1 to 3 m in front: the corrected finger within 1 degree (median), every one nearer than learned', () => {
    const hs = at([1, 2, 3]);
    summary('1 to 3 m', hs);
    expect(hs.length).toBeGreaterThanOrEqual(6);
    // The models alone leave several degrees (about 7): the correction is what brings it in.
    expect(median(hs.map((h) => h.learned))).toBeGreaterThan(3);
    expect(median(hs.map((h) => h.corrected))).toBeLessThanOrEqual(1);
    for (const h of hs) {
      expect(h.corrected).toBeLessThanOrEqual(6);
      expect(h.corrected).toBeLessThan(h.learned);
    }
  });

  it('0.7 m: the correction engages where the learned finger is within its band, and helps', () => {
    const hs = at([0.7]);
    summary('0.7 m', hs);
    const inBand = hs.filter((h) => h.learned < AIM_NONE_DEG);
    expect(inBand.length).toBeGreaterThanOrEqual(12);
    expect(median(inBand.map((h) => h.corrected))).toBeLessThan(
      median(inBand.map((h) => h.learned)) - 10,
    );
  });

  it('0.3 and 0.5 m: the hand ends at the target, the finger far off it, and the correction fades out', () => {
    for (const d of [0.3, 0.5]) {
      const hs = at([d]);
      summary(`${d} m`, hs);
      expect(hs.length).toBeGreaterThanOrEqual(12);
      // The index base at (or beyond) the target's distance from the shoulder: no turn of the
      // upper arm alone points a finger there at the target.
      for (const h of hs) expect(h.reach).toBeGreaterThan(0.9);
      expect(median(hs.map((h) => h.learned))).toBeGreaterThan(AIM_NONE_DEG);
      // Beyond the band the correction leaves the pose alone.
      for (const h of hs.filter((h) => h.learned > AIM_NONE_DEG))
        expect(h.corrected).toBeCloseTo(h.learned, 6);
    }
  });
});
