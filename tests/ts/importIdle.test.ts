/**
 * importIdle (the 'rlanimate' entry): a Mixamo-rigged file's animation as canonical poses for
 * poseClip, hips included (an idle sways them), and an ImportError for a file it cannot use.
 */
import { describe, expect, it } from 'vitest';
import {
  ImportError,
  breathingIdle,
  canonicalRig as rig,
  fkRig,
  importIdle,
} from '../../src/index.ts';
import { gestureToGlb } from '../../src/tools.ts';

const HIPS = rig.index('Hips');

/** |cos| of half the angle between two rotations [w, x, y, z]: 1 when they are the same. */
const sameRotation = (a: ArrayLike<number>, b: ArrayLike<number>, at: number) =>
  Math.abs(a[at] * b[at] + a[at + 1] * b[at + 1] + a[at + 2] * b[at + 2] + a[at + 3] * b[at + 3]);

describe('importIdle', () => {
  it("reads a GLB idle back as the poses it plays, the hips' sway kept", async () => {
    const idle = breathingIdle(rig, rig.neutral, { seconds: 2, amplitude: 3 });
    const bytes = new Uint8Array(await gestureToGlb(rig, idle, 'idle'));
    const poses = await importIdle(rig, bytes);
    expect(poses).toHaveLength(idle.length);
    const swayed = idle.findIndex((p) => sameRotation(p, rig.neutral, HIPS * 4) < 0.9999);
    expect(swayed, 'the idle turns the hips somewhere').toBeGreaterThan(0);
    for (const t of [0, swayed, idle.length - 1]) {
      expect(sameRotation(poses[t], idle[t], HIPS * 4), `hips @${t}`).toBeGreaterThan(0.9999);
      const a = fkRig(rig, idle[t]).positions.slice(),
        b = fkRig(rig, poses[t]).positions;
      const j = rig.index('Head') * 3;
      expect(Math.hypot(a[j] - b[j], a[j + 1] - b[j + 1], a[j + 2] - b[j + 2])).toBeLessThan(2e-3);
    }
  });

  it('rejects a file it cannot read, and a still one, with an ImportError saying why', async () => {
    const garbage = importIdle(rig, new TextEncoder().encode('not a motion file'));
    await expect(garbage).rejects.toBeInstanceOf(ImportError);
    const still = new Uint8Array(
      await gestureToGlb(rig, [Float64Array.from(rig.neutral)], 'still'),
    );
    await expect(importIdle(rig, still)).rejects.toBeInstanceOf(ImportError);
    await expect(importIdle(rig, still)).rejects.toThrow(/animation|frame/);
  });
});
