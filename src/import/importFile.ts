/**
 * One file to one clip on the canonical rig: parse (three.js loaders), match the skeleton,
 * sample the main animation at 30 fps, trim rest, label. Works on bytes, so the CLI and the
 * browser's file picker share it.
 */
import { makeClip, type Clip, type ClipLabel } from '../data/clip.ts';
import { clipPositions } from '../eval/evaluateClips.ts';
import type { Rig } from '../rig/rig.ts';
import { ImportError } from './fbxCheck.ts';
import { activeRange, labelMotion, type MotionLabel } from './label.ts';
import { loadAnimatedFile, silenceLoaderWarnings } from './loadFile.ts';
import { mainAnimation, matchSkeleton, sampleAnimation } from './retarget.ts';

export const IMPORTER_VERSION = 'rlanimate-import-1';
/** Shorter clips cannot be scored (the smoothness filter spans 11 frames). */
export const MIN_FRAMES = 12;

export type GestureType = 'point' | 'wave';

export interface ImportedClip {
  clip: Clip;
  motion: MotionLabel;
  /** Where the type came from, and any disagreement with the motion. */
  typeSource: 'flag' | 'folder' | 'motion';
  flags: string[];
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

/**
 * Imports one file. `type` forces the gesture type; otherwise the folder, otherwise the motion
 * decides. The wave exaggeration is provisional (0.5) until a corpus scales it.
 */
export async function importFile(
  rig: Rig,
  bytes: Uint8Array,
  path: string,
  type?: GestureType,
): Promise<ImportedClip> {
  const file = await loadAnimatedFile(bytes);
  const match = matchSkeleton(rig, file.root);
  const animation = mainAnimation(file.animations, match);
  const quiet = silenceLoaderWarnings(); // the mixer warns about tracks on unmatched nodes
  let frames: Float64Array[];
  try {
    frames = sampleAnimation(rig, file.root, match, animation);
  } finally {
    quiet.restore();
  }
  const name = (path.split(/[\\/]/).pop() ?? path).replace(/\.[^.]*$/, '');
  const provisional = (label: ClipLabel) =>
    makeClip(rig, name, frames, label, { source: path, sha256: null, importer: IMPORTER_VERSION });
  const whole = clipPositions(
    rig,
    provisional({ type: 'wave', arm: 'left', exaggeration: 0.5, frames: 0 }),
  );
  const sampled = frames.length;
  const range = activeRange(whole);
  if (!range) throw new ImportError('the animation does not move (both hands stay within 1.5 cm)');
  frames = frames.slice(range[0], range[1] + 1);
  if (frames.length < MIN_FRAMES)
    throw new ImportError(
      `only ${frames.length} frames of motion after trimming rest (${MIN_FRAMES} needed)`,
    );
  const motion = labelMotion(
    clipPositions(rig, provisional({ type: 'wave', arm: 'left', exaggeration: 0.5, frames: 0 })),
  );
  const folder = typeFromFolder(path);
  const chosen = type ?? folder ?? motion.motionType;
  const typeSource = type ? 'flag' : folder ? 'folder' : 'motion';
  const flags: string[] = [];
  if (chosen !== motion.motionType)
    flags.push(
      `labelled ${chosen} (${typeSource}) but the motion looks like ${motion.motionType === 'wave' ? 'waving' : 'pointing'} (${motion.oscillation.reversals} reversals)`,
    );
  const label: ClipLabel =
    chosen === 'point'
      ? { type: 'point', arm: motion.arm, target: motion.target, frames: 0 }
      : { type: 'wave', arm: motion.arm, exaggeration: 0.5, frames: 0 };
  const clip = makeClip(rig, name, frames, label, {
    source: path,
    sha256: await sha256Hex(bytes),
    importer: IMPORTER_VERSION,
  });
  return {
    clip,
    motion,
    typeSource,
    flags,
    info: {
      scheme: match.scheme,
      prefix: match.prefix,
      animation: animation.name,
      sourceFrames: sampled,
      kind: file.kind,
    },
  };
}
