/**
 * Writes a dataset folder: clips/, index.json and summary.json. The folder is built beside
 * its destination and renamed into place, so a failure never leaves half a dataset, and an
 * existing dataset is only replaced when asked to.
 */
import { existsSync, mkdirSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import type { Dataset, DatasetSummary } from './dataset.ts';

export interface DatasetIndex {
  format: 'rlanimate-dataset';
  version: 1;
  source: string;
  seed: number | null;
  rigSha256: string;
  train: string[];
  test: string[];
  seen: string[];
}

export function writeDataset(
  out: string,
  data: Dataset,
  meta: { source: string; seed: number | null; rigSha256: string },
  summary: DatasetSummary,
  replace = false,
): void {
  const dest = resolve(out);
  if (existsSync(dest) && !replace)
    throw new Error(`${out} already exists; pass --force to replace it`);
  mkdirSync(dirname(dest), { recursive: true });
  const tmp = `${dest}.tmp-${process.pid}`;
  rmSync(tmp, { recursive: true, force: true });
  try {
    mkdirSync(join(tmp, 'clips'), { recursive: true });
    for (const clip of [...data.train, ...data.test])
      writeFileSync(join(tmp, 'clips', `${clip.name}.json`), JSON.stringify(clip));
    const index: DatasetIndex = {
      format: 'rlanimate-dataset',
      version: 1,
      ...meta,
      train: data.train.map((c) => `clips/${c.name}.json`),
      test: data.test.map((c) => `clips/${c.name}.json`),
      seen: data.seen.map((n) => `clips/${n}.json`),
    };
    writeFileSync(join(tmp, 'index.json'), JSON.stringify(index, null, 1) + '\n');
    writeFileSync(join(tmp, 'summary.json'), JSON.stringify(summary, null, 1) + '\n');
    const old = `${dest}.old-${process.pid}`;
    if (existsSync(dest)) renameSync(dest, old);
    renameSync(tmp, dest);
    rmSync(old, { recursive: true, force: true });
  } catch (e) {
    rmSync(tmp, { recursive: true, force: true });
    throw e;
  }
}
