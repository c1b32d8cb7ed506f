/**
 * One file to one clip on the canonical rig: parse (three.js loaders), match the skeleton,
 * sample the main animation at 30 fps, fold the hips into the body, trim rest, label, flag.
 * Works on bytes, so the CLI and the browser's file picker share it. Nothing in a clip's label
 * depends on the other files imported with it.
 */
import { clipFingertips, makeClip, type Clip, type ClipLabel } from '../data/clip.ts';
import { clipPositions } from '../data/clipPositions.ts';
import { toTipSequence } from '../metrics/index.ts';
import type { GestureType } from '../rig/objective.ts';
import { foldHips } from '../rig/pose.ts';
import type { Rig } from '../rig/rig.ts';
import { ImportError } from './fbxCheck.ts';
import { motionFlags, type ClipFlag } from './flags.ts';
import { activeRange, labelMotion, type MotionLabel } from './label.ts';
import { sampleFile } from './sampleFile.ts';
import { WAVE_EXAGGERATION_SCALE, waveExaggeration } from './waveScale.ts';

export const IMPORTER_VERSION = 'rlanimate-import-2';
/** Shorter clips cannot be scored (the smoothness filter spans 11 frames). */
export const MIN_FRAMES = 12;

export interface ImportedClip {
  clip: Clip;
  motion: MotionLabel;
  /** Where the type came from. */
  typeSource: 'flag' | 'folder' | 'motion';
  /** Why the clip should not train as it stands (flags.ts); empty for a clean clip. */
  flags: ClipFlag[];
  info: { scheme: string; prefix: string; animation: string; sourceFrames: number; kind: string };
}

export async function sha256Hex(bytes: Uint8Array): Promise<string> {
  const digest = await globalThis.crypto.subtle.digest('SHA-256', bytes as BufferSource);
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}

/** The gesture a folder name implies ('point', 'pointing', 'wave', 'waving'), if any. */
export function typeFromFolder(path: string): GestureType | null {
  const parts = path.split(/[\\/]/).slice(0, -1).reverse();
  for (const p of parts) {
    if (/^point(ing)?s?$/i.test(p)) return 'point';
    if (/^wav(e|es|ing)$/i.test(p)) return 'wave';
  }
  return null;
}

/** A file's style name: its base name without extension, as a lower-case slug. */
export function styleFromPath(path: string): string {
  const base = (path.split(/[\\/]/).pop() ?? path).replace(/\.[^.]*$/, '');
  return (
    base
      .toLowerCase()
      .replace(/[^a-z0-9]+/g, '-')
      .replace(/^-+|-+$/g, '') || 'unnamed'
  );
}

/**
 * Imports one file. `type` forces the gesture type; otherwise the folder, otherwise the motion
 * decides. The clip's style group is its own style until a batch groups it with its near-copies.
 */
export async function importFile(
  rig: Rig,
  bytes: Uint8Array,
  path: string,
  type?: GestureType,
  animation?: string,
): Promise<ImportedClip> {
  const sampled = await sampleFile(rig, bytes, animation);
  let frames = sampled.frames;
  for (const pose of frames) foldHips(rig, pose, pose);
  const name = (path.split(/[\\/]/).pop() ?? path).replace(/\.[^.]*$/, '');
  const style = styleFromPath(path);
  const provenance = {
    source: path,
    sha256: null,
    importer: IMPORTER_VERSION,
    style,
    styleGroup: style,
  };
  const unlabelled = (poses: Float64Array[]) =>
    makeClip(
      rig,
      name,
      poses,
      { type: 'wave', arm: 'left', exaggeration: 0.5, frames: 0 },
      provenance,
    );
  const range = activeRange(clipPositions(rig, unlabelled(frames)));
  if (!range) throw new ImportError('the animation does not move (both hands stay within 1.5 cm)');
  frames = frames.slice(range[0], range[1] + 1);
  if (frames.length < MIN_FRAMES)
    throw new ImportError(
      `only ${frames.length} frames of motion after trimming rest (${MIN_FRAMES} needed)`,
    );
  const trimmed = unlabelled(frames);
  const x = clipPositions(rig, trimmed);
  const fingertips = clipFingertips(rig, trimmed);
  const tips = toTipSequence(fingertips, 'fingertips');
  const motion = labelMotion(x, fingertips);
  const folder = typeFromFolder(path);
  const chosen = type ?? folder ?? motion.motionType;
  const typeSource = type ? 'flag' : folder ? 'folder' : 'motion';
  const label: ClipLabel =
    chosen === 'point'
      ? { type: 'point', arm: motion.arm, target: motion.target, frames: 0 }
      : {
          type: 'wave',
          arm: motion.arm,
          exaggeration: waveExaggeration(motion.waveMeasure),
          frames: 0,
          exaggerationScale: WAVE_EXAGGERATION_SCALE,
        };
  const clip = makeClip(rig, name, frames, label, {
    ...provenance,
    sha256: await sha256Hex(bytes),
  });
  return {
    clip,
    motion,
    typeSource,
    flags: motionFlags(x, tips, rig.fps, chosen, typeSource, motion),
    info: {
      scheme: sampled.match.scheme,
      prefix: sampled.match.prefix,
      animation: sampled.animation,
      sourceFrames: sampled.frames.length,
      kind: sampled.kind,
    },
  };
}
