/**
 * The procedural default dataset's clips: deterministic from a seed, no download needed.
 * Left-arm gestures are generated directly; right-arm ones are generated for the mirrored
 * target and mirrored, so both arms share one motion model.
 */
import { pointDirection, shoulderRestPosition, type Arm } from '../../rig/objective.ts';
import { mirrorMap, mirrorPose } from '../../rig/pose.ts';
import type { Rig } from '../../rig/rig.ts';
import { makeClip, type Clip, type ClipLabel } from '../clip.ts';
import { SeededRandom } from '../random.ts';
import { drawPointingStyle, pointingFrames } from './pointing.ts';
import { drawWavingStyle, wavingFrames } from './waving.ts';

export const PROCEDURAL_VERSION = 'procedural-1';

/** A target over the front hemisphere: azimuth within +-80 deg, elevation -30..60 deg, 0.5..3 m from the shoulder. */
export function drawTarget(
  rig: Rig,
  rng: SeededRandom,
  arm: Arm,
  ranges = { azimuth: [-80, 80], elevation: [-30, 60], distance: [0.5, 3] },
): [number, number, number] {
  const az = (rng.uniform(ranges.azimuth[0], ranges.azimuth[1]) * Math.PI) / 180;
  const el = (rng.uniform(ranges.elevation[0], ranges.elevation[1]) * Math.PI) / 180;
  const r = rng.uniform(ranges.distance[0], ranges.distance[1]);
  const s = shoulderRestPosition(rig, arm);
  const round = (v: number) => Math.round(v * 1e6) / 1e6;
  return [
    round(s[0] + r * Math.sin(az) * Math.cos(el)),
    round(s[1] + r * Math.sin(el)),
    round(s[2] + r * Math.cos(az) * Math.cos(el)),
  ];
}

function mirrored(rig: Rig, frames: Float64Array[]): Float64Array[] {
  const map = mirrorMap(rig);
  return frames.map((f) => {
    const out = new Float64Array(f.length);
    mirrorPose(map, f, out);
    return out;
  });
}

export function proceduralPoint(
  rig: Rig,
  seed: number,
  index: number,
  arm: Arm,
  target: [number, number, number],
): Clip {
  pointDirection(rig, target, arm); // refuses a target at the shoulder or not finite
  const rng = new SeededRandom(seed).fork(index);
  const style = drawPointingStyle(rng);
  const breath = rng.uniform(0.004, 0.01);
  const leftTarget: [number, number, number] =
    arm === 'left' ? target : [-target[0], target[1], target[2]];
  const frames = pointingFrames(rig, leftTarget, style, breath);
  return finish(rig, seed, index, arm, frames, { type: 'point', arm, target, frames: 0 });
}

export function proceduralWave(
  rig: Rig,
  seed: number,
  index: number,
  arm: Arm,
  exaggeration: number,
): Clip {
  const rng = new SeededRandom(seed).fork(index);
  const style = drawWavingStyle(rng);
  const breath = rng.uniform(0.004, 0.01);
  const frames = wavingFrames(rig, exaggeration, style, breath);
  return finish(rig, seed, index, arm, frames, { type: 'wave', arm, exaggeration, frames: 0 });
}

/** Mirrors a left-arm gesture for the right arm, then names and labels the clip. */
function finish(
  rig: Rig,
  seed: number,
  index: number,
  arm: Arm,
  left: Float64Array[],
  label: ClipLabel,
): Clip {
  const frames = arm === 'right' ? mirrored(rig, left) : left;
  const name = `${label.type}-${arm}-${String(index).padStart(3, '0')}`;
  return makeClip(
    rig,
    name,
    frames,
    { ...label, frames: frames.length },
    {
      source: `procedural:${seed}:${index}`,
      sha256: null,
      importer: PROCEDURAL_VERSION,
      // One style per gesture: the generator draws its timing and manner from one model each.
      style: `procedural-${label.type}`,
      styleGroup: `procedural-${label.type}`,
    },
  );
}
