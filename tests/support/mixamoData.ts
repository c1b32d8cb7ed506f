/**
 * ../shared/mixamo for the tests: whether it is there, whether CI requires it, and the dataset
 * built from it by the CLI, once per version of the importer and the data code (cached under the
 * system's temporary folder; built into a fresh folder and renamed, so parallel test files never
 * read a half-written one).
 */
import { createHash } from 'node:crypto';
import { existsSync, mkdtempSync, readdirSync, readFileSync, renameSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { binary } from './cliRun.ts';
import { repoRoot } from './helpers.ts';

/** The Mixamo clips (docs/data.md): RLANIMATE_MIXAMO_DIR, or ../shared/mixamo beside the checkout. */
export const mixamo = process.env.RLANIMATE_MIXAMO_DIR || join(repoRoot, '..', 'shared', 'mixamo');
export const requireShared = process.env.RLANIMATE_REQUIRE_SHARED === '1';
export const haveShared = existsSync(mixamo);
/** Run the real-data tests: where the data is, or where CI requires it (they then fail without it). */
export const realData = haveShared || requireShared;
const NEEDS_CLIPS =
  'needs the Mixamo clips: set RLANIMATE_MIXAMO_DIR or put them at ../shared/mixamo';
/** Why a test that reads `path` among the clips skips here, or null. */
export function fileMissing(path: string): string | null {
  return existsSync(path) ? null : `${NEEDS_CLIPS} (${path} not found)`;
}
/** Why a real-data test skips here, or null. */
export const clipsMissing = fileMissing(mixamo);

function codeHash(): string {
  const h = createHash('sha256');
  for (const dir of ['src/import', 'src/data', 'src/data/procedural', 'src/rig']) {
    const abs = join(repoRoot, dir);
    for (const f of readdirSync(abs).sort())
      if (f.endsWith('.ts')) h.update(f).update(readFileSync(join(abs, f)));
  }
  h.update(readFileSync(join(mixamo, 'SOURCES.tsv')));
  return h.digest('hex').slice(0, 16);
}

/** The folder of `rlanimate dataset --source ../shared/mixamo` (seed 1), built on first use. */
export function mixamoDataset(): string {
  if (!haveShared) throw new Error(`the Mixamo clips are required but ${mixamo} is missing`);
  const out = join(tmpdir(), `rlanimate-test-mixamo-${codeHash()}`);
  if (existsSync(join(out, 'index.json'))) return out;
  const building = join(mkdtempSync(join(tmpdir(), 'rlanimate-building-')), 'data');
  const r = binary('dataset', '--source', mixamo, '--out', building, '--no-contact-sheet');
  if (r.status !== 0) throw new Error(`building the Mixamo dataset failed: ${r.stderr}`);
  try {
    renameSync(building, out);
  } catch {
    // Another test file built it meanwhile: use theirs.
    rmSync(building, { recursive: true, force: true });
  }
  return out;
}
