/**
 * Turn statistics from real standing-turn clips (FBX or glTF, any Mixamo prefix, any frame rate):
 * each clip is sampled onto the canonical rig (sampleFile), its hips' yaw taken out as the turn
 * and the rest of the hips folded into the spine and legs, as the agent's poses are. The clips
 * are classed by side and by angle (about 90 or about 180 degrees); each class keeps the curves
 * of its medoid clip, time-normalised: the yaw as a fraction of the turn, and the spine's and
 * legs' rotations as offsets from a steady blend of the clip's first and last poses. What this
 * returns is what public/models/turns.json holds (agent/turnClips.ts reads it).
 */
import {
  TURNS_FORMAT,
  TURNS_VERSION,
  type TurnClassFile,
  type TurnsFile,
} from '../agent/turnClips.ts';
import { foldHips } from '../rig/pose.ts';
import { angleBetween, inv, mul, normalize } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import { ImportError } from './fbxCheck.ts';
import { sha256Hex } from './importFile.ts';
import { sampleFile } from './sampleFile.ts';

/** The joints whose rotations a turn lays over the stance. */
export const TURN_JOINTS = [
  'Spine',
  'Spine1',
  'Spine2',
  'LeftUpLeg',
  'LeftLeg',
  'LeftFoot',
  'LeftToeBase',
  'RightUpLeg',
  'RightLeg',
  'RightFoot',
  'RightToeBase',
];
/** Samples of each time-normalised curve. */
export const TURN_SAMPLES = 17;
/** Clips that turn less than this (degrees) are not turns. */
const MIN_TURN_DEG = 45;
/** Turns up to this (degrees) are in the 90 class, larger ones in the 180 class. */
const CLASS_SPLIT_DEG = 135;
const DIGITS = 1e4;

interface TurnClip {
  file: string;
  sha256: string;
  frames: number;
  seconds: number;
  angleDeg: number;
  className: string;
  yaw: number[];
  /** [samples][joints * 4] */
  offsets: number[][];
}

export interface TurnSource {
  /** The name the provenance lists (the file's name). */
  file: string;
  bytes: Uint8Array;
}

/** The turns file for `sources`; a file that is not a usable turn is an ImportError naming it. */
export async function turnStatistics(
  rig: Rig,
  sources: readonly TurnSource[],
  command: string,
): Promise<TurnsFile> {
  if (sources.length === 0) throw new ImportError('no turn clips given');
  const clips: TurnClip[] = [];
  for (const s of sources) {
    try {
      clips.push(await turnClip(rig, s));
    } catch (e) {
      throw new ImportError(`${s.file}: ${(e as Error).message}`);
    }
  }
  const names = [...new Set(clips.map((c) => c.className))].sort();
  const classes: TurnClassFile[] = names.map((name) => {
    const members = clips.filter((c) => c.className === name);
    const best = medoid(members);
    return {
      name,
      angleDeg: round(best.angleDeg),
      seconds: round(best.seconds),
      clip: best.file,
      yaw: best.yaw.map(round),
      offsets: best.offsets.map((row) => row.map(round)),
    };
  });
  return {
    format: TURNS_FORMAT,
    version: TURNS_VERSION,
    rig: rig.sha256,
    samples: TURN_SAMPLES,
    joints: TURN_JOINTS,
    provenance: {
      command,
      clips: clips.map((c) => ({
        file: c.file,
        sha256: c.sha256,
        frames: c.frames,
        angleDeg: round(c.angleDeg),
        class: c.className,
      })),
    },
    classes,
  };
}

const round = (v: number) => Math.round(v * DIGITS) / DIGITS || 0;

/** The angle (radians) of q's twist about +Y. */
const yawOf = (q: ArrayLike<number>, o: number) => 2 * Math.atan2(q[o + 2], q[o]);

async function turnClip(rig: Rig, source: TurnSource): Promise<TurnClip> {
  const { frames } = await sampleFile(rig, source.bytes);
  if (frames.length < 3) throw new Error(`${frames.length} frames: too short for a turn`);
  const hips = rig.index('Hips') * 4;
  const joints = TURN_JOINTS.map((n) => rig.index(n));
  const yaw: number[] = [];
  const poses = frames.map((pose) => {
    let y = yawOf(pose, hips);
    // Unwrapped, so a turn past 180 degrees keeps counting.
    if (yaw.length > 0) y += 2 * Math.PI * Math.round((yaw[yaw.length - 1] - y) / (2 * Math.PI));
    yaw.push(y);
    // The hips without their yaw, folded into their children.
    const unturn = [Math.cos(-y / 2), 0, Math.sin(-y / 2), 0];
    const p = Float64Array.from(pose);
    mul(p, hips, unturn, 0, p, hips);
    normalize(p, hips, p, hips);
    foldHips(rig, p, p);
    return p;
  });
  const total = yaw[yaw.length - 1] - yaw[0];
  const angleDeg = (total * 180) / Math.PI;
  if (Math.abs(angleDeg) < MIN_TURN_DEG)
    throw new Error(
      `the hips turn ${angleDeg.toFixed(1)} degrees: not a standing turn (at least ${MIN_TURN_DEG})`,
    );
  const n = frames.length;
  const first = poses[0],
    last = poses[n - 1];
  const q = new Float64Array(4),
    steady = new Float64Array(4);
  const curveYaw: number[] = [];
  const offsets: number[][] = [];
  for (let i = 0; i < TURN_SAMPLES; i++) {
    const u = i / (TURN_SAMPLES - 1);
    const x = u * (n - 1),
      a = Math.min(n - 2, Math.floor(x)),
      f = x - a;
    curveYaw.push((yaw[a] + (yaw[a + 1] - yaw[a]) * f - yaw[0]) / total);
    const row: number[] = [];
    for (const j of joints) {
      nlerp(q, poses[a], poses[a + 1], j * 4, f);
      nlerp(steady, first, last, j * 4, u);
      // offset = steady^-1 * pose: the identity at both ends.
      inv(steady, 0, steady, 0);
      mul(q, 0, steady, 0, q, 0);
      if (q[0] < 0) for (let c = 0; c < 4; c++) q[c] = -q[c];
      row.push(...q);
    }
    offsets.push(row);
  }
  const side = total > 0 ? 'left' : 'right';
  const size = Math.abs(angleDeg) <= CLASS_SPLIT_DEG ? 90 : 180;
  return {
    file: source.file,
    sha256: await sha256Hex(source.bytes),
    frames: n,
    seconds: (n - 1) / rig.fps,
    angleDeg,
    className: `${side}-${size}`,
    yaw: curveYaw,
    offsets,
  };
}

/** out[0..4] = the normalised blend of a[o..] and b[o..] by f, the short way round. */
function nlerp(
  out: Float64Array,
  a: ArrayLike<number>,
  b: ArrayLike<number>,
  o: number,
  f: number,
) {
  const dot = a[o] * b[o] + a[o + 1] * b[o + 1] + a[o + 2] * b[o + 2] + a[o + 3] * b[o + 3];
  const s = dot < 0 ? -1 : 1;
  for (let c = 0; c < 4; c++) out[c] = a[o + c] * (1 - f) + s * b[o + c] * f;
  normalize(out, 0, out, 0);
}

/** The clip nearest all the others of its class (summed distance over the curves); ties go to the first by name. */
function medoid(members: TurnClip[]): TurnClip {
  const sorted = [...members].sort((a, b) => (a.file < b.file ? -1 : a.file > b.file ? 1 : 0));
  let best = sorted[0],
    bestCost = Infinity;
  for (const a of sorted) {
    let cost = 0;
    for (const b of sorted) if (a !== b) cost += distance(a, b);
    if (cost < bestCost - 1e-12) {
      best = a;
      bestCost = cost;
    }
  }
  return best;
}

/** Mean over the samples of the yaw fractions' difference (radians of the turn) and the joints' angles. */
function distance(a: TurnClip, b: TurnClip): number {
  let d = 0;
  for (let i = 0; i < TURN_SAMPLES; i++) {
    d += Math.abs(a.yaw[i] * a.angleDeg - b.yaw[i] * b.angleDeg) * (Math.PI / 180);
    for (let k = 0; k < TURN_JOINTS.length; k++)
      d += angleBetween(a.offsets[i], k * 4, b.offsets[i], k * 4);
  }
  return d / TURN_SAMPLES;
}
