/**
 * Constructed clips for the eval tests: targets ahead of a shoulder, and clips under a name of
 * their own.
 */
import type { Clip } from '../../src/data/clip.ts';
import type { Arm } from '../../src/rig/objective.ts';
import { shoulderRestPosition } from '../../src/rig/objective.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';

const DEG = Math.PI / 180;

/** A target 2 m from the arm's shoulder, `azimuth` degrees towards +X from straight ahead. */
export function ahead(arm: Arm, azimuth: number, elevation = 0): [number, number, number] {
  const s = shoulderRestPosition(rig, arm);
  const a = azimuth * DEG,
    e = elevation * DEG;
  return [
    s[0] + 2 * Math.sin(a) * Math.cos(e),
    s[1] + 2 * Math.sin(e),
    s[2] + 2 * Math.cos(a) * Math.cos(e),
  ];
}

export const named = (clip: Clip, name: string, source = `test:${name}`): Clip => ({
  ...clip,
  name,
  provenance: { ...clip.provenance, source, style: name, styleGroup: name },
});
