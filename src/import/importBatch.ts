/**
 * A batch of files to clips: each file imports or is rejected with its reason (the rest of the
 * batch goes on). Labels are each file's own; what the batch adds is which clips are near-copies
 * of one another (nearCopies.ts), recorded as each clip's style group.
 */
import { clipPositions } from '../data/clipPositions.ts';
import type { GestureType } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';
import { ImportError } from './fbxCheck.ts';
import { importFile, type ImportedClip } from './importFile.ts';
import { nearCopyGroups } from './nearCopies.ts';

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
  /**
   * Near-copies among the imported clips, per gesture type (flagged clips included), each group
   * sorted by source and named by its first member's style.
   */
  groups: { styleGroup: string; type: GestureType; members: ImportedClip[] }[];
}

/** The reason a file failed: ours as written, anything else named as an importer fault. */
export function rejectionReason(e: unknown): string {
  if (e instanceof ImportError) return e.message;
  return `importer error (please report it): ${(e as Error)?.message ?? String(e)}`;
}

/** The groups of two or more near-copies, by their source files, for an import report. */
export function nearCopyReport(groups: BatchResult['groups']) {
  return groups
    .filter((g) => g.members.length > 1)
    .map((g) => ({
      styleGroup: g.styleGroup,
      type: g.type,
      files: g.members.map((c) => c.clip.provenance.source),
    }));
}

/** Groups near-copies of each gesture type and sets every clip's style group to its group's. */
export function groupNearCopies(rig: Rig, imported: ImportedClip[]): BatchResult['groups'] {
  const groups: BatchResult['groups'] = [];
  for (const type of ['point', 'wave'] as const) {
    const items = imported
      .filter((c) => c.clip.label.type === type)
      .map((c) => ({
        clip: c,
        source: c.clip.provenance.source,
        arm: c.clip.label.arm,
        positions: clipPositions(rig, c.clip),
      }));
    for (const g of nearCopyGroups(items)) {
      const members = g.map((i) => i.clip);
      const styleGroup = members[0].clip.provenance.style;
      for (const c of members) c.clip.provenance.styleGroup = styleGroup;
      groups.push({ styleGroup, type, members });
    }
  }
  return groups;
}

export async function importBatch(
  rig: Rig,
  files: SourceFile[],
  type?: GestureType,
  animation?: string,
): Promise<BatchResult> {
  const imported: ImportedClip[] = [];
  const rejected: Rejection[] = [];
  for (const f of files) {
    try {
      imported.push(await importFile(rig, f.bytes, f.path, type, animation));
    } catch (e) {
      rejected.push({ file: f.path, reason: rejectionReason(e) });
    }
  }
  // Names must be unique within a batch (the same file name in two folders).
  const used = new Map<string, number>();
  for (const c of imported) {
    const n = (used.get(c.clip.name) ?? 0) + 1;
    used.set(c.clip.name, n);
    if (n > 1) c.clip.name = `${c.clip.name}-${n}`;
  }
  return { imported, rejected, groups: groupNearCopies(rig, imported) };
}

/** One line per file for the import report, then the groups of near-copies. */
export function reportLines(result: BatchResult): string[] {
  const lines = result.imported.map((c) => {
    const l = c.clip.label;
    const what =
      l.type === 'point'
        ? `point ${l.arm} target [${l.target.map((v) => v.toFixed(2)).join(', ')}]`
        : `wave ${l.arm} exaggeration ${l.exaggeration.toFixed(2)}`;
    const flags = c.flags.length
      ? `  FLAGGED: ${c.flags.map((f) => `${f.code}: ${f.reason}`).join('; ')}`
      : '';
    return `imported ${c.clip.provenance.source}: ${what}, ${l.frames} frames of ${c.info.sourceFrames} after trimming rest (${c.info.scheme} names, prefix '${c.info.prefix}')${flags}`;
  });
  for (const r of result.rejected) lines.push(`rejected ${r.file}: ${r.reason}`);
  for (const g of result.groups)
    if (g.members.length > 1)
      lines.push(
        `near-copies ${g.styleGroup}: ${g.members.map((c) => c.clip.provenance.source).join(', ')}`,
      );
  const flagged = result.imported.filter((c) => c.flags.length).length;
  lines.push(
    `${result.imported.length} imported (${flagged} flagged), ${result.rejected.length} rejected`,
  );
  return lines;
}
