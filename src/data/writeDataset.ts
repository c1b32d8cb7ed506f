/**
 * Writes a dataset folder: clips/, index.json and summary.json. The folder is built whole beside
 * its destination and renamed into place (writeFolderAtomic), so a failure never leaves half a
 * dataset, and an existing dataset is only replaced when asked to.
 */
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { writeFolderAtomic } from '../io/atomicWrite.ts';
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
  if (existsSync(out) && !replace)
    throw new Error(`${out} already exists; pass --force to replace it`);
  writeFolderAtomic(out, (folder) => {
    mkdirSync(join(folder, 'clips'));
    for (const clip of [...data.train, ...data.test])
      writeFileSync(join(folder, 'clips', `${clip.name}.json`), JSON.stringify(clip));
    const index: DatasetIndex = {
      format: 'rlanimate-dataset',
      version: 1,
      ...meta,
      train: data.train.map((c) => `clips/${c.name}.json`),
      test: data.test.map((c) => `clips/${c.name}.json`),
      seen: data.seen.map((n) => `clips/${n}.json`),
    };
    writeFileSync(join(folder, 'index.json'), JSON.stringify(index, null, 1) + '\n');
    writeFileSync(join(folder, 'summary.json'), JSON.stringify(summary, null, 1) + '\n');
  });
}
