/** The metrics of what a viewer sees of the hands (src/metrics/handClearance.ts), on built poses. */
import { describe, expect, it } from 'vitest';
import {
  faceClearanceM,
  handHeadPenetrationM,
  holdDriftM,
  holdFrames,
  speedSpikeRatio,
  wristTravelM,
  HAND_RADIUS_M,
  HEAD_RADIUS_M,
  type HeadSequence,
  type PositionSequence,
  type TipSequence,
} from '../../src/metrics/index.ts';

type P = [number, number, number];
/** A sequence where the right arm's joints are given per frame; the left hangs still. */
function frames(right: { elbow: P; wrist: P; index: P; tip: P }[]) {
  const n = right.length;
  const x: PositionSequence = { frames: n, data: new Float64Array(n * 30) };
  const tips: TipSequence = { frames: n, data: new Float64Array(n * 6) };
  const head: HeadSequence = { frames: n, data: new Float64Array(n * 6) };
  right.forEach((r, t) => {
    const left: P[] = [
      [0.06, 0.44, 0],
      [0.2, 0.47, 0],
      [0.3, 0.2, 0],
      [0.33, -0.05, 0],
      [0.34, -0.12, 0],
    ];
    const rightArm: P[] = [[-0.06, 0.44, 0], [-0.2, 0.47, 0], r.elbow, r.wrist, r.index];
    [...left, ...rightArm].forEach((p, j) => x.data.set(p, t * 30 + j * 3));
    tips.data.set([0.34, -0.2, 0], t * 6);
    tips.data.set(r.tip, t * 6 + 3);
    head.data.set([0, 0.58, 0.01, 0, 0.79, 0.01], t * 6);
  });
  return { x, tips, head };
}

const hanging = {
  elbow: [-0.3, 0.2, 0] as P,
  wrist: [-0.33, -0.05, 0] as P,
  index: [-0.34, -0.12, 0] as P,
  tip: [-0.34, -0.2, 0] as P,
};

describe('hand clearance', () => {
  it('a hand over the face is in the head; a hand at the side is clear', () => {
    const face = {
      elbow: [-0.25, 0.5, 0.2] as P,
      wrist: [-0.05, 0.65, 0.12] as P,
      index: [0, 0.68, 0.1] as P,
      tip: [0.03, 0.7, 0.1] as P,
    };
    const a = frames([hanging, face, hanging]);
    // 10 cm from the head's axis: 3 cm into the head's and the hand's capsules.
    expect(handHeadPenetrationM(a.x, a.tips, a.head)).toBeCloseTo(0.035, 2);
    expect(faceClearanceM(a.x, a.tips, a.head, 'right')).toBeCloseTo(-0.035, 2);
    const b = frames([hanging, hanging]);
    expect(handHeadPenetrationM(b.x, b.tips, b.head)).toBe(0);
    // The hanging hand's gap: from the head's axis, less the two radii.
    const gap = faceClearanceM(b.x, b.tips, b.head, 'right');
    expect(gap).toBeCloseTo(Math.hypot(0.33, 0.58 + 0.05, 0.01) - HEAD_RADIUS_M - HAND_RADIUS_M, 1);
    expect(() => faceClearanceM(b.x, b.tips, a.head, 'right')).toThrow(
      'head has 3 frames, the positions 2',
    );
  });

  it('the hold is the run of extended frames, and its drift is the fingertip wandering over it', () => {
    const reach = (z: number, tip: P) => ({
      elbow: [-0.25, 0.35, 0.2] as P,
      wrist: [-0.22, 0.4, 0.45] as P,
      index: [-0.21, 0.4, 0.45 + z] as P,
      tip,
    });
    const still = frames([
      hanging,
      reach(-0.3, [-0.2, 0.4, 0.3]),
      reach(0.1, [-0.2, 0.4, 0.6]),
      reach(0.1, [-0.2, 0.4, 0.6]),
      hanging,
    ]);
    expect(holdFrames(still.x, 'right')).toEqual([2, 4]);
    expect(holdDriftM(still.x, still.tips, 'right')).toBe(0);
    const sinking = frames([
      hanging,
      reach(0.1, [-0.2, 0.4, 0.6]),
      reach(0.1, [-0.2, 0.35, 0.6]),
      reach(0.1, [-0.2, 0.3, 0.6]),
      hanging,
    ]);
    expect(holdDriftM(sinking.x, sinking.tips, 'right')).toBeCloseTo(0.1, 9);
  });

  it('a speed spike is a step much faster than its neighbours, outside the hold', () => {
    const along = (zs: number[]) =>
      frames(
        zs.map((z) => ({
          elbow: [-0.3, 0.2, 0] as P,
          wrist: [-0.33, -0.05, z] as P,
          index: [-0.34, -0.12, z] as P,
          tip: [-0.34, -0.2, z] as P,
        })),
      );
    // A reach that eases in and out (smoothstep over 20 steps), then holds.
    const ease = (n: number) =>
      Array.from(
        { length: n },
        (_, t) => Math.min(1, t / 20) ** 2 * (3 - 2 * Math.min(1, t / 20)) * 0.5,
      );
    const smooth = along(ease(30));
    expect(speedSpikeRatio(smooth.x, smooth.tips, 'right')).toBeLessThan(1.3);
    // The same with 6 cm arriving in one step mid-reach.
    const hitch = along(ease(30).map((z, t) => z + (t >= 8 ? 0.06 : 0)));
    expect(speedSpikeRatio(hitch.x, hitch.tips, 'right')).toBeGreaterThan(2);
  });

  it("a wave's wrist travel is its side-to-side range while the forearm is raised", () => {
    const up = (x: number) => ({
      elbow: [-0.35, 0.45, 0.05] as P,
      wrist: [x, 0.7, 0.05] as P,
      index: [x, 0.78, 0.05] as P,
      tip: [x, 0.85, 0.05] as P,
    });
    const w = frames([hanging, up(-0.3), up(-0.5), up(-0.35), hanging]);
    expect(wristTravelM(w.x, 'right')).toBeCloseTo(0.2, 9);
    expect(wristTravelM(frames([hanging]).x, 'right')).toBe(0);
    expect(() => wristTravelM(w.x, 'up' as any)).toThrow();
  });
});
