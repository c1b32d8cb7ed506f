import { strictNumber } from './strictNumber.ts';
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { proceduralDataset, summarize, type Dataset } from '../data/dataset.ts';
import { importedDataset } from '../import/importedDataset.ts';
import { writeDataset } from '../data/writeDataset.ts';
import { typeFromFolder } from '../import/importFile.ts';
import { importBatch, type Rejection, type SourceFile } from '../import/importBatch.ts';
import { listMotionFiles, readSource } from '../import/sourceFiles.ts';
import { canonicalRig, shoulderRestPosition } from '../rig/index.ts';
import { UsageError, fileProblem } from './errors.ts';

export const datasetUsage =
  'rlanimate dataset --source procedural|DIR --out data/NAME [--seed N] [--force] [--keep-flagged] [--no-contact-sheet]';

const PYTHON = process.env.RLANIMATE_PYTHON ?? '.venv/bin/python';

/**
 * Imports DIR's point/ and wave/ folders (any depth); other files are listed as skipped, flagged
 * clips are left out unless `keepFlagged`.
 */
async function fromFolder(dir: string, seed: number, keepFlagged: boolean) {
  if (!existsSync(dir))
    throw new UsageError(`--source ${dir}: no such folder (or use 'procedural')`);
  const sources: SourceFile[] = [];
  const skipped: Rejection[] = [];
  for (const path of listMotionFiles([dir])) {
    if (!typeFromFolder(path)) {
      skipped.push({ file: path, reason: 'not in a point/ or wave/ folder' });
      continue;
    }
    const s = readSource(path);
    if ('error' in s) skipped.push({ file: path, reason: s.error });
    else sources.push(s);
  }
  const rig = canonicalRig;
  const batch = await importBatch(rig, sources);
  try {
    const { data, report } = importedDataset(rig, batch, seed, { keepFlagged });
    return {
      data,
      extra: {
        import: {
          files: sources.length,
          imported: batch.imported.length,
          rejected: batch.rejected,
          skipped,
          ...report,
        },
      },
    };
  } catch (e) {
    throw new UsageError(`${dir}: ${(e as Error).message}`);
  }
}

/** Builds the paper's protocol from the procedural generator or a folder of Mixamo files. */
export async function datasetCommand(argv: string[]): Promise<string> {
  const { values } = parseArgs({
    args: argv,
    options: {
      source: { type: 'string' },
      out: { type: 'string' },
      seed: { type: 'string', default: '1' },
      force: { type: 'boolean', default: false },
      'keep-flagged': { type: 'boolean', default: false },
      'no-contact-sheet': { type: 'boolean', default: false },
    },
    strict: true,
  });
  if (!values.source || !values.out) throw new UsageError(`usage: ${datasetUsage}`);
  const seed = strictNumber(values.seed);
  if (!Number.isInteger(seed) || seed < 0)
    throw new UsageError(`--seed must be a non-negative integer, not '${values.seed}'`);
  const rig = canonicalRig;
  let data: Dataset;
  let extra = {};
  if (values.source === 'procedural') {
    if (values['keep-flagged'])
      throw new UsageError('--keep-flagged applies to imported clips, not --source procedural');
    data = proceduralDataset(rig, seed);
  } else ({ data, extra } = await fromFolder(values.source, seed, values['keep-flagged']));
  const summary = { ...summarize(rig, data, (arm) => shoulderRestPosition(rig, arm)), ...extra };
  try {
    writeDataset(
      values.out,
      data,
      { source: values.source, seed, rigSha256: rig.sha256 },
      summary,
      values.force,
    );
  } catch (e) {
    const file = fileProblem(e, values.out);
    throw new UsageError(file ? `--out ${values.out}: ${file}` : (e as Error).message);
  }
  // The contact sheets are drawn by the Python side (matplotlib), when its environment is there.
  let contactSheet: string[] | string =
    `not drawn (run: ${PYTHON} -m rlanimate.contact_sheet ${values.out} --split train test)`;
  if (!values['no-contact-sheet'] && existsSync(PYTHON)) {
    // Both splits in one process: the interpreter and its imports cost seconds each start.
    const r = spawnSync(
      PYTHON,
      ['-m', 'rlanimate.contact_sheet', values.out!, '--split', 'train', 'test'],
      { encoding: 'utf8' },
    );
    contactSheet =
      r.status === 0 ? r.stdout.trim().split('\n') : `failed: ${r.stderr.trim().split('\n').pop()}`;
  }
  return JSON.stringify({ out: values.out, contactSheet, ...summary });
}
