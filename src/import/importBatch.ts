/**
 * A batch of files to clips: each file imports or is rejected with its reason (the rest of the
 * batch goes on), and the waves' exaggerations are scaled over the batch.
 */
import type { Rig } from '../rig/rig.ts';
import { ImportError } from './fbxCheck.ts';
import { importFile, type GestureType, type ImportedClip } from './importFile.ts';
import { waveExaggerationScale, type WaveMeasure } from './label.ts';

export interface SourceFile {
  path: string;
  bytes: Uint8Array;
}

export interface Rejection {
  file: string;
  reason: string;
}

export interface BatchResult {
  imported: ImportedClip[];
  rejected: Rejection[];
  /** Maps a wave measure to the batch's exaggeration scale (null when no wave imported). */
  exaggeration: ((m: WaveMeasure) => number) | null;
}

/** The reason a file failed: ours as written, anything else named as an importer fault. */
export function rejectionReason(e: unknown): string {
  if (e instanceof ImportError) return e.message;
  return `importer error (please report it): ${(e as Error)?.message ?? String(e)}`;
}

export async function importBatch(
  rig: Rig,
  files: SourceFile[],
  type?: GestureType,
): Promise<BatchResult> {
  const imported: ImportedClip[] = [];
  const rejected: Rejection[] = [];
  for (const f of files) {
    try {
      imported.push(await importFile(rig, f.bytes, f.path, type));
    } catch (e) {
      rejected.push({ file: f.path, reason: rejectionReason(e) });
    }
  }
  const waves = imported.filter((c) => c.clip.label.type === 'wave');
  const exaggeration = waves.length
    ? waveExaggerationScale(waves.map((c) => c.motion.waveMeasure))
    : null;
  for (const c of waves)
    if (c.clip.label.type === 'wave')
      c.clip.label.exaggeration = exaggeration!(c.motion.waveMeasure);
  // Names must be unique within a batch (the same file name in two folders).
  const used = new Map<string, number>();
  for (const c of imported) {
    const n = (used.get(c.clip.name) ?? 0) + 1;
    used.set(c.clip.name, n);
    if (n > 1) c.clip.name = `${c.clip.name}-${n}`;
  }
  return { imported, rejected, exaggeration };
}

/** One line per file for the import report. */
export function reportLines(result: BatchResult): string[] {
  const lines = result.imported.map((c) => {
    const l = c.clip.label;
    const what =
      l.type === 'point'
        ? `point ${l.arm} target [${l.target.map((v) => v.toFixed(2)).join(', ')}]`
        : `wave ${l.arm} exaggeration ${l.exaggeration.toFixed(2)}`;
    const flags = c.flags.length ? `  FLAGGED: ${c.flags.join('; ')}` : '';
    return `imported ${c.clip.provenance.source}: ${what}, ${l.frames} frames of ${c.info.sourceFrames} after trimming rest (${c.info.scheme} names, prefix '${c.info.prefix}')${flags}`;
  });
  for (const r of result.rejected) lines.push(`rejected ${r.file}: ${r.reason}`);
  const flagged = result.imported.filter((c) => c.flags.length).length;
  lines.push(
    `${result.imported.length} imported (${flagged} flagged), ${result.rejected.length} rejected`,
  );
  return lines;
}
