/**
 * The turn statistics the agent steps with (public/models/turns.json, docs/contract.md "Turns"):
 * for each class of real standing turn (left or right, about 90 or 180 degrees), the
 * time-normalised curves of one clip retargeted to the canonical rig: the hips' yaw as a
 * fraction of the turn, and the spine's and legs' local rotations as offsets from a steady
 * blend of the clip's first and last poses (the identity at both ends), so that the steps can be
 * laid over any stance. `rlanimate turns` derives the file (import/turnStats.ts).
 */
import type { Rig } from '../rig/rig.ts';

export const TURNS_FORMAT = 'rlanimate-turns';
export const TURNS_VERSION = 1;

export interface TurnClassFile {
  /** 'left-90', 'right-180', ...: the side (left turns toward +X, positive yaw) and the angle's class. */
  name: string;
  /** The clip's measured turn of the hips, degrees (positive to the left). */
  angleDeg: number;
  /** The clip's length, seconds. */
  seconds: number;
  /** The clip the curves are from (the class's medoid), by file name. */
  clip: string;
  /** [samples] the hips' yaw from the first frame, as a fraction of angleDeg (0 at the start, 1 at the end). */
  yaw: number[];
  /** [samples][joints * 4] each joint's offset [w, x, y, z] at each sample. */
  offsets: number[][];
}

export interface TurnsFile {
  format: string;
  version: number;
  /** The canonical rig's sha256 the curves are on. */
  rig: string;
  samples: number;
  joints: string[];
  provenance: {
    command: string;
    clips: { file: string; sha256: string; frames: number; angleDeg: number; class: string }[];
  };
  classes: TurnClassFile[];
}

/** One class's curves, sampled at normalised time u in [0, 1]. */
export class TurnCurves {
  readonly angle: number;
  readonly seconds: number;
  private readonly yaw: Float64Array;
  private readonly offsets: Float64Array;
  private readonly samples: number;
  private readonly width: number;
  private i = 0;
  private f = 0;

  constructor(c: TurnClassFile, joints: number) {
    this.angle = (c.angleDeg * Math.PI) / 180;
    this.seconds = c.seconds;
    this.samples = c.yaw.length;
    this.width = joints * 4;
    this.yaw = Float64Array.from(c.yaw);
    this.offsets = Float64Array.from(c.offsets.flat());
  }

  /** The fraction of the turn the hips have made at u. */
  yawAt(u: number): number {
    this.locate(u);
    const { i, f } = this;
    return this.yaw[i] + (this.yaw[i + 1] - this.yaw[i]) * f;
  }

  /** Joint slot `k`'s offset at u into out[o..o+4] (normalised linear blend of the two samples). */
  offsetAt(u: number, k: number, out: Float64Array, o: number): void {
    this.locate(u);
    const { i, f } = this;
    const a = i * this.width + k * 4,
      b = a + this.width;
    const d = this.offsets;
    const s = d[a] * d[b] + d[a + 1] * d[b + 1] + d[a + 2] * d[b + 2] + d[a + 3] * d[b + 3] < 0;
    let n = 0;
    for (let c = 0; c < 4; c++) {
      const v = d[a + c] * (1 - f) + (s ? -d[b + c] : d[b + c]) * f;
      out[o + c] = v;
      n += v * v;
    }
    n = Math.sqrt(n) || 1;
    for (let c = 0; c < 4; c++) out[o + c] /= n;
  }

  /** The sample before u and the fraction of the way to the next, into i and f (allocating nothing). */
  private locate(u: number): void {
    const x = Math.min(1, Math.max(0, u)) * (this.samples - 1);
    this.i = Math.min(this.samples - 2, Math.floor(x));
    this.f = x - this.i;
  }
}

/** A turns file checked against the rig, its classes ready to sample. */
export interface TurnSet {
  /** The rig's index of each joint the offsets are for. */
  joints: Int32Array;
  left: TurnCurves[];
  right: TurnCurves[];
}

/** Checks a turns file (its shape, and that it is for `rig`); a bad one throws naming the field. */
export function parseTurns(rig: Rig, file: unknown, where = 'turns.json'): TurnSet {
  const bad = (what: string): never => {
    throw new Error(`${where}: ${what}`);
  };
  const f = file as TurnsFile;
  if (typeof f !== 'object' || f === null || f.format !== TURNS_FORMAT)
    bad(`not an ${TURNS_FORMAT} file (format ${JSON.stringify(f?.format)})`);
  if (f.version !== TURNS_VERSION) bad(`version ${f.version}, expected ${TURNS_VERSION}`);
  if (f.rig !== rig.sha256) bad(`made for the rig ${f.rig}, not this rig (${rig.sha256})`);
  if (!Array.isArray(f.joints) || f.joints.length === 0)
    bad('joints must be a list of joint names');
  const joints = Int32Array.from(f.joints, (n) => rig.index(n));
  if (!Number.isInteger(f.samples) || f.samples < 2)
    bad(`samples must be an integer >= 2, not ${f.samples}`);
  const set: TurnSet = { joints, left: [], right: [] };
  if (!Array.isArray(f.classes)) bad('classes must be a list');
  for (const c of f.classes) {
    const name = `class ${JSON.stringify(c?.name)}`;
    if (!Number.isFinite(c?.angleDeg) || c.angleDeg === 0)
      bad(`${name}: angleDeg must be a non-zero number`);
    if (!(c.seconds > 0)) bad(`${name}: seconds must be positive`);
    if (!Array.isArray(c.yaw) || c.yaw.length !== f.samples || !c.yaw.every(Number.isFinite))
      bad(`${name}: yaw must be ${f.samples} numbers`);
    if (
      !Array.isArray(c.offsets) ||
      c.offsets.length !== f.samples ||
      !c.offsets.every(
        (row) =>
          Array.isArray(row) && row.length === joints.length * 4 && row.every(Number.isFinite),
      )
    )
      bad(`${name}: offsets must be ${f.samples} rows of ${joints.length * 4} numbers`);
    (c.angleDeg > 0 ? set.left : set.right).push(new TurnCurves(c, joints.length));
  }
  if (set.left.length === 0 || set.right.length === 0)
    bad('needs at least one left turn and one right turn');
  return set;
}

/** The class of the side `angle` turns to whose angle is nearest |angle|. */
export function nearestTurn(set: TurnSet, angle: number): TurnCurves {
  const side = angle > 0 ? set.left : set.right;
  let best = side[0];
  for (const c of side)
    if (
      Math.abs(Math.abs(c.angle) - Math.abs(angle)) <
      Math.abs(Math.abs(best.angle) - Math.abs(angle))
    )
      best = c;
  return best;
}
