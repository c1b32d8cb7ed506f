import { mkdirSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import {
  importBatch,
  nearCopyReport,
  reportLines,
  type Rejection,
  type SourceFile,
} from '../import/importBatch.ts';
import { listMotionFiles, readSource } from '../import/sourceFiles.ts';
import { canonicalRig } from '../rig/index.ts';
import { writeFilesAtomic, type OutputFile } from '../io/atomicWrite.ts';
import { UsageError, fileProblem } from './errors.ts';
import type { CommandResult } from './result.ts';

export const importUsage =
  'rlanimate import FILES|DIRS... --out DIR [--type point|wave] [--animation NAME] [--json]';

/** The `format` of import-report.json, by which a reader of DIR tells it from the clips. */
export const IMPORT_REPORT_FORMAT = 'rlanimate-import-report';

/**
 * The clips and the report into `out`, all or none (writeFilesAtomic): a failure puts back every
 * file it would have replaced and removes the folders it made, so DIR is as it was. DIR is not
 * built whole and renamed, as a dataset is: it may hold earlier imports, which stay.
 */
function writeImport(out: string, files: OutputFile[]): void {
  let made: string | undefined;
  try {
    made = mkdirSync(out, { recursive: true });
    writeFilesAtomic(files);
  } catch (e) {
    if (made) rmSync(made, { recursive: true, force: true });
    const problem = fileProblem(e, out);
    if (problem) throw new UsageError(`--out ${out}: ${problem}; nothing was written`);
    throw e;
  }
}

/**
 * Imports FBX/GLB files to clips in DIR and reports each file in DIR/import-report.json; the
 * clips and the report are written together or not at all. Exit code 1 if any file failed.
 */
export async function importCommand(argv: string[]): Promise<CommandResult> {
  const { values, positionals } = parseArgs({
    args: argv,
    options: {
      out: { type: 'string' },
      type: { type: 'string' },
      animation: { type: 'string' },
      json: { type: 'boolean', default: false },
    },
    allowPositionals: true,
    strict: true,
  });
  if (!values.out || positionals.length === 0) throw new UsageError(`usage: ${importUsage}`);
  if (values.type !== undefined && values.type !== 'point' && values.type !== 'wave')
    throw new UsageError(`--type must be point or wave, not '${values.type}'`);
  const paths = listMotionFiles(positionals);
  if (paths.length === 0)
    throw new UsageError(`no .fbx, .glb or .gltf files in ${positionals.join(' ')}`);
  const sources: SourceFile[] = [];
  const unreadable: Rejection[] = [];
  for (const p of paths) {
    const s = readSource(p);
    if ('error' in s) unreadable.push({ file: p, reason: s.error });
    else sources.push(s);
  }
  const rig = canonicalRig;
  const result = await importBatch(
    rig,
    sources,
    values.type as 'point' | 'wave' | undefined,
    values.animation,
  );
  result.rejected.unshift(...unreadable);
  const report = {
    format: IMPORT_REPORT_FORMAT,
    imported: result.imported.map((c) => ({
      file: c.clip.provenance.source,
      clip: `${c.clip.name}.json`,
      label: { ...c.clip.label },
      typeSource: c.typeSource,
      flags: c.flags,
      style: c.clip.provenance.style,
      styleGroup: c.clip.provenance.styleGroup,
      skeleton: `${c.info.scheme} '${c.info.prefix}'`,
    })),
    rejected: result.rejected,
    nearCopies: nearCopyReport(result.groups),
  };
  const out = values.out;
  writeImport(out, [
    ...result.imported.map((c) => ({
      path: join(out, `${c.clip.name}.json`),
      data: JSON.stringify(c.clip),
    })),
    { path: join(out, 'import-report.json'), data: JSON.stringify(report, null, 1) + '\n' },
  ]);
  const output = values.json ? JSON.stringify(report) : reportLines(result).join('\n');
  return { output, code: result.rejected.length ? 1 : 0 };
}
