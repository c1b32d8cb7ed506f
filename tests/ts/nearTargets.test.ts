/**
 * The shipped agent's visible finger at the hold, with the aim correction as shipped and without
 * it, for targets in front of a shoulder: near ones (0.3, 0.5 and 0.7 m from it) and ones 1 to
 * 3 m away. The models point at both themselves (training's task episodes cover 0.3 to 3 m); near
 * a target they bend the elbow and point with the fingertip short of it, and the correction turns
 * the last degrees onto the target at every distance.
 */
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadModels, portrayBatch, type AgentModels } from '../../src/agent/index.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { median } from '../../src/eval/summary.ts';
import { SIDE, SHOULDER, TIP_SIDE } from '../../src/metrics/joints.ts';
import { FRAME_SIZE, TIP_FRAME_SIZE, apexFrame, fingerErrorDeg } from '../../src/metrics/index.ts';
import { canonicalRig as rig, type Arm, type Gesture } from '../../src/rig/index.ts';
import { shoulderRestPosition } from '../../src/rig/objective.ts';
import { repoRoot } from '../support/helpers.ts';

/** What the shipped models reach (public/models/README.md), with a small margin. */
const LEARNED_FAR_DEG = 3.5; // 3.2 measured
const LEARNED_NEAR_DEG = 5; // the target near the body: 4.0, 4.6 and 4.3 measured at 0.3, 0.5, 0.7 m
/** From 0.5 m the fingertip stops well short (11 cm or more); at 0.3 m by 1 to 6 cm. */
const SHORT_FROM_HALF_M = 0.08;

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
  /** How far short of the target's distance from the shoulder the fingertip stops (m), learned. */
  shortM: number;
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
      const apex = apexFrame(x, t.arm);
      const o = apex * FRAME_SIZE + SIDE[t.arm] * 3 + SHOULDER * 3;
      const s = x.data.slice(o, o + 3);
      const k = apex * TIP_FRAME_SIZE + TIP_SIDE[t.arm] * 3;
      const tip = learned[i].tips.data.slice(k, k + 3);
      const from = (p: ArrayLike<number>) => Math.hypot(p[0] - s[0], p[1] - s[1], p[2] - s[2]);
      holds.set(t, {
        learned: fingerErrorDeg(x, learned[i].tips, t.target, t.arm),
        corrected: fingerErrorDeg(corrected[i].positions, corrected[i].tips, t.target, t.arm),
        shortM: from(t.target) - from(tip),
      });
    });
    for (const t of targets) {
      const h = holds.get(t)!;
      console.log(
        `${t.distance} m ${t.arm.padEnd(5)} az ${String(t.azimuth).padStart(3)} el ${String(t.elevation).padStart(3)}: learned ${h.learned.toFixed(1).padStart(5)}, corrected ${h.corrected.toFixed(1).padStart(5)} degrees; fingertip ${(100 * h.shortM).toFixed(0)} cm short of the target`,
      );
    }
  }, 120_000);

  const at = (distances: number[]) =>
    targets.filter((t) => distances.includes(t.distance)).map((t) => holds.get(t)!);
  const summary = (what: string, hs: Hold[]) =>
    console.log(
      `${what} (${hs.length}): median learned ${median(hs.map((h) => h.learned)).toFixed(1)}, corrected ${median(hs.map((h) => h.corrected)).toFixed(1)} degrees; worst corrected ${Math.max(...hs.map((h) => h.corrected)).toFixed(1)}`,
    );

  it('1 to 3 m in front: the learned finger near the target, the corrected one on it', () => {
    const hs = at([1, 2, 3]);
    summary('1 to 3 m', hs);
    expect(hs.length).toBe(54);
    expect(median(hs.map((h) => h.learned))).toBeLessThanOrEqual(LEARNED_FAR_DEG);
    expect(median(hs.map((h) => h.corrected))).toBeLessThanOrEqual(0.1);
    for (const h of hs) expect(h.corrected).toBeLessThanOrEqual(1);
  });

  it('0.3 to 0.7 m: the elbow bends, the fingertip stops short, and the finger points at it', () => {
    for (const d of [0.3, 0.5, 0.7]) {
      const hs = at([d]);
      summary(`${d} m`, hs);
      expect(hs.length).toBe(18);
      expect(median(hs.map((h) => h.learned))).toBeLessThanOrEqual(LEARNED_NEAR_DEG);
      expect(median(hs.map((h) => h.corrected))).toBeLessThanOrEqual(0.1);
      // Never through the target: the fingertip ends nearer the shoulder than the target is.
      for (const h of hs) expect(h.shortM).toBeGreaterThan(d >= 0.5 ? SHORT_FROM_HALF_M : 0);
      // At 0.3 m, low and across the body, turning the upper arm leaves 4 degrees (one target).
      for (const h of hs) expect(h.corrected).toBeLessThanOrEqual(d >= 0.5 ? 1 : 5);
    }
  });
});
