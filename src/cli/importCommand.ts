import { mkdirSync, renameSync, writeFileSync } from 'node:fs';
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
import { UsageError } from './errors.ts';
import type { CommandResult } from './result.ts';

export const importUsage =
  'rlanimate import FILES|DIRS... --out DIR [--type point|wave] [--animation NAME] [--json]';

/**
 * Imports FBX/GLB files to clips in DIR and reports each file. Every clip is written to a
 * temporary name and renamed, so DIR never holds half a clip; exit code 1 if any file failed.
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
  mkdirSync(values.out, { recursive: true });
  for (const c of result.imported) {
    const dest = join(values.out, `${c.clip.name}.json`);
    const tmp = `${dest}.tmp-${process.pid}`;
    writeFileSync(tmp, JSON.stringify(c.clip));
    renameSync(tmp, dest);
  }
  const report = {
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
  const reportPath = join(values.out, 'import-report.json');
  writeFileSync(`${reportPath}.tmp-${process.pid}`, JSON.stringify(report, null, 1) + '\n');
  renameSync(`${reportPath}.tmp-${process.pid}`, reportPath);
  const output = values.json ? JSON.stringify(report) : reportLines(result).join('\n');
  return { output, code: result.rejected.length ? 1 : 0 };
}
