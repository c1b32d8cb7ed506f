/**
 * The clips `rlanimate eval` scores and the training clips it compares with, from --clips: a
 * dataset folder (its index.json) gives the split asked for and its training clips; another
 * folder (an import's, say) its *.json files (or those of its clips/ folder); a file itself.
 * JSON of another `format` (import-report.json) is skipped with a note; a clip that cannot be
 * scored is a UsageError naming its file.
 */
import { existsSync, readdirSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { CLIP_FORMAT, MAX_FRAMES, clipPoses, type Clip } from '../data/clip.ts';
import { SG_WINDOW } from '../metrics/index.ts';
import { gestureHead } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';
import { clipGesture } from '../eval/agentPortrayer.ts';
import { UsageError } from './errors.ts';
import { readJsonFile } from './readJson.ts';

export const SPLITS = ['test', 'seen', 'train', 'all'] as const;
export type Split = (typeof SPLITS)[number];

export interface EvalClips {
  clips: Clip[];
  training: Clip[];
}

/**
 * Reads and checks one clip file; every problem names the file. Every frame is checked (a zero
 * or non-unit rotation names its frame and joint), and one longer than the runtime portrays is
 * refused.
 */
export function readClip(rig: Rig, file: string): Clip {
  const clip = readJsonFile(file, 'clip') as Clip;
  return checkClip(rig, file, clip);
}

function checkClip(rig: Rig, file: string, clip: Clip): Clip {
  if (Array.isArray(clip?.rotations) && clip.rotations.length > MAX_FRAMES)
    throw new UsageError(
      `${file}: ${clip.rotations.length} frames is more than the ${MAX_FRAMES} a gesture may have`,
    );
  try {
    clipPoses(rig, clip, file);
    gestureHead(rig, clipGesture(clip));
  } catch (e) {
    const message = (e as Error).message;
    throw new UsageError(message.startsWith(file) ? message : `${file}: ${message}`);
  }
  if (clip.rotations.length < SG_WINDOW)
    throw new UsageError(
      `${file}: ${clip.rotations.length} frames is too short to score (${SG_WINDOW} needed)`,
    );
  return clip;
}

/**
 * A clip file's clip, or, for JSON of another `format` that the project writes beside its clips
 * (an import report, a dataset's index), the note that it was skipped.
 */
function clipOrNote(rig: Rig, file: string): Clip | { note: string } {
  const data = readJsonFile(file, 'clip') as { format?: unknown };
  const format = data !== null && typeof data === 'object' ? data.format : undefined;
  if (typeof format === 'string' && format !== CLIP_FORMAT)
    return { note: `--clips: skipped ${file} (${format}, not a clip)` };
  return checkClip(rig, file, data as Clip);
}

function datasetLists(index: string, split: Split): { clips: string[]; training: string[] } {
  const data = readJsonFile(index, 'dataset index') as Record<string, unknown>;
  const list = (key: string): string[] => {
    const names = data?.[key];
    if (!Array.isArray(names) || !names.every((n) => typeof n === 'string'))
      throw new UsageError(`${index} has no '${key}' list of clip files`);
    return names;
  };
  const training = list('train');
  const clips = split === 'all' ? [...training, ...list('test')] : list(split);
  return { clips, training };
}

/** The clip files of one --clips path and, for a dataset, its training clip files. */
function filesOf(path: string, split: Split): { clips: string[]; training: string[] } {
  if (!existsSync(path)) throw new UsageError(`--clips: ${path} does not exist`);
  if (!statSync(path).isDirectory()) return { clips: [path], training: [] };
  const index = join(path, 'index.json');
  if (existsSync(index)) {
    const lists = datasetLists(index, split);
    const at = (n: string) => join(path, n);
    return { clips: lists.clips.map(at), training: lists.training.map(at) };
  }
  const dir = existsSync(join(path, 'clips')) ? join(path, 'clips') : path;
  const clips = readdirSync(dir)
    .filter((f) => f.endsWith('.json'))
    .sort()
    .map((f) => join(dir, f));
  if (clips.length === 0) throw new UsageError(`--clips: ${path} holds no clip files (*.json)`);
  return { clips, training: [] };
}

/** `notes`: a line for each file skipped as not a clip, for stderr. */
export function readEvalClips(
  rig: Rig,
  paths: readonly string[],
  split: Split,
): EvalClips & { notes: string[] } {
  const byFile = new Map<string, Clip | { note: string }>();
  const read = (file: string) => {
    let got = byFile.get(file);
    if (!got) byFile.set(file, (got = clipOrNote(rig, file)));
    return got;
  };
  const clipsOf = (files: string[]) => files.map(read).filter((c): c is Clip => !('note' in c));
  const lists = paths.map((p) => filesOf(p, split));
  const clips = clipsOf(lists.flatMap((l) => l.clips));
  const training = clipsOf([...new Set(lists.flatMap((l) => l.training))]);
  const notes = [...byFile.values()].flatMap((c) => ('note' in c ? [c.note] : []));
  return { clips, training, notes };
}
