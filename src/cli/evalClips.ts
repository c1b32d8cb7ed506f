/**
 * The clips `rlanimate eval` scores and the training clips it compares with, from --clips: a
 * dataset folder (its index.json) gives the split asked for and its training clips; another
 * folder its *.json files (or those of its clips/ folder); a file itself. A clip that cannot be
 * scored is a UsageError naming its file.
 */
import { existsSync, readdirSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { clipPoses, type Clip } from '../data/clip.ts';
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

/** Reads and checks one clip file; every problem names the file. */
export function readClip(rig: Rig, file: string): Clip {
  const clip = readJsonFile(file, 'clip') as Clip;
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

export function readEvalClips(rig: Rig, paths: readonly string[], split: Split): EvalClips {
  const byFile = new Map<string, Clip>();
  const read = (file: string) => {
    let clip = byFile.get(file);
    if (!clip) byFile.set(file, (clip = readClip(rig, file)));
    return clip;
  };
  const lists = paths.map((p) => filesOf(p, split));
  return {
    clips: lists.flatMap((l) => l.clips.map(read)),
    training: [...new Set(lists.flatMap((l) => l.training))].map(read),
  };
}
