import { existsSync, readdirSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { AgentPool } from '../agent/pool.ts';
import { directoryReader } from '../agent/nodeReader.ts';
import { clipPoses, type Clip } from '../data/clip.ts';
import { evaluateClips, meansByType } from '../eval/evaluateClips.ts';
import { canonicalRig } from '../rig/index.ts';
import { UsageError } from './errors.ts';
import { readJsonFile } from './readJson.ts';

export const evalUsage =
  'rlanimate eval --models DIR --clips DIR|FILES... [--split test|seen|train|all] [--json]';

/** The clip files named: a dataset folder gives its split, another folder its *.json files. */
function clipFiles(paths: string[], split: string): string[] {
  return paths.flatMap((p) => {
    if (!existsSync(p)) throw new UsageError(`--clips: ${p} does not exist`);
    if (!statSync(p).isDirectory()) return [p];
    const index = join(p, 'index.json');
    if (existsSync(index)) {
      const data = readJsonFile(index, 'dataset index') as Record<string, string[]>;
      const names = split === 'all' ? [...data.train, ...data.test] : data[split];
      if (!Array.isArray(names)) throw new UsageError(`${index} has no '${split}' split`);
      return names.map((n) => join(p, n));
    }
    const dir = existsSync(join(p, 'clips')) ? join(p, 'clips') : p;
    return readdirSync(dir)
      .filter((f) => f.endsWith('.json'))
      .sort()
      .map((f) => join(dir, f));
  });
}

export async function evalCommand(argv: string[]): Promise<string> {
  const { values, positionals } = parseArgs({
    args: argv,
    options: {
      models: { type: 'string' },
      clips: { type: 'string', multiple: true },
      split: { type: 'string', default: 'test' },
      json: { type: 'boolean', default: false },
    },
    allowPositionals: true,
    strict: true,
  });
  const paths = [...(values.clips ?? []), ...positionals];
  if (!values.models || paths.length === 0) throw new UsageError(`usage: ${evalUsage}`);
  if (!['test', 'seen', 'train', 'all'].includes(values.split))
    throw new UsageError(`--split must be test, seen, train or all, not '${values.split}'`);
  const rig = canonicalRig;
  const clips: Clip[] = [];
  const skipped: { file: string; reason: string }[] = [];
  for (const file of clipFiles(paths, values.split)) {
    try {
      const clip = readJsonFile(file, 'clip') as Clip;
      clipPoses(rig, clip, file);
      if (clip.rotations.length < 11)
        throw new Error(
          `${file}: ${clip.rotations.length} frames is too short to score (11 needed)`,
        );
      clips.push(clip);
    } catch (e) {
      skipped.push({ file, reason: (e as Error).message });
    }
  }
  let pool: AgentPool;
  try {
    pool = await AgentPool.load(directoryReader(values.models), rig, {
      size: Math.max(1, clips.length),
    });
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  const results = clips.length ? await evaluateClips(pool, rig, clips) : [];
  const report = { models: values.models, clips: results, means: meansByType(results), skipped };
  if (values.json) return JSON.stringify(report);
  const rows = results.map(
    (r) =>
      `${r.name.padEnd(28)} ${r.type.padEnd(5)} ${r.arm.padEnd(5)} score ${r.score.toFixed(2).padStart(7)}  smoothness ${r.smoothness.toFixed(2).padStart(6)}  jerk ${r.jerk.toFixed(1).padStart(6)}${r.pointingErrorDeg === undefined ? '' : `  pointing ${r.pointingErrorDeg.toFixed(1)} deg`}`,
  );
  const means = Object.entries(report.means).map(
    ([k, m]) =>
      `mean ${k.padEnd(5)} (${m.clips}) score ${m.score.toFixed(2)}  smoothness ${m.smoothness.toFixed(2)}  jerk ${m.jerk.toFixed(1)}${m.pointingErrorDegMedian === undefined ? '' : `  median pointing ${m.pointingErrorDegMedian.toFixed(1)} deg`}`,
  );
  const skips = skipped.map((s) => `skipped ${s.file}: ${s.reason}`);
  return [...rows, ...means, ...skips].join('\n');
}
