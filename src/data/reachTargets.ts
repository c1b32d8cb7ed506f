/**
 * Where a user can click without the character turning (the runtime turns past 60 degrees from
 * ahead), as `probe` draws its targets: about the pointing shoulder's rest position, azimuth
 * from across the body (negative) to the arm's own side, elevation, and distance, log-uniform so
 * that a third of the targets are within 0.7 m, where the elbow must bend. Training's task
 * episodes draw from the same range (training/rlanimate/reaim.py).
 */
import type { SeededRandom } from './random.ts';
import { bodyTargetProblem } from '../rig/bodyTarget.ts';
import { shoulderRestPosition, type Arm } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';

export const REACH_RANGES = {
  azimuthDeg: [-45, 90],
  elevationDeg: [-60, 75],
  distanceM: [0.3, 3],
} as const;

/** The distance bands (metres from the shoulder) pointing is reported in. */
export const DISTANCE_BANDS: [number, number][] = [
  [0.3, 0.5],
  [0.5, 0.7],
  [0.7, 1],
  [1, 3],
];

/** A target's place about the arm's shoulder: azimuth positive towards the arm's own side. */
export interface ReachPlace {
  distanceM: number;
  azimuthDeg: number;
  elevationDeg: number;
}

export function reachPlace(rig: Rig, arm: Arm, target: ArrayLike<number>): ReachPlace {
  const s = shoulderRestPosition(rig, arm);
  const own = arm === 'left' ? 1 : -1; // the character's left is +x
  const d = [own * (target[0] - s[0]), target[1] - s[1], target[2] - s[2]];
  const r = Math.hypot(d[0], d[1], d[2]);
  const deg = 180 / Math.PI;
  return {
    distanceM: r,
    azimuthDeg: Math.atan2(d[0], d[2]) * deg,
    elevationDeg: Math.asin(d[1] / r) * deg,
  };
}

/** A target drawn over REACH_RANGES for `arm`, drawn again where it falls on the body. */
export function drawReachTarget(rig: Rig, rng: SeededRandom, arm: Arm): [number, number, number] {
  const s = shoulderRestPosition(rig, arm);
  const own = arm === 'left' ? 1 : -1;
  const { azimuthDeg: az, elevationDeg: el, distanceM: dist } = REACH_RANGES;
  for (;;) {
    const a = (rng.uniform(az[0], az[1]) * Math.PI) / 180;
    const e = (rng.uniform(el[0], el[1]) * Math.PI) / 180;
    const r = dist[0] * (dist[1] / dist[0]) ** rng.uniform(0, 1);
    const target: [number, number, number] = [
      s[0] + own * r * Math.sin(a) * Math.cos(e),
      s[1] + r * Math.sin(e),
      s[2] + r * Math.cos(a) * Math.cos(e),
    ];
    if (bodyTargetProblem(rig, target) === null) return target;
  }
}
