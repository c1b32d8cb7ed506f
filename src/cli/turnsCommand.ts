import { basename } from 'node:path';
import { parseArgs } from 'node:util';
import { TURN_JOINTS, turnStatistics } from '../import/turnStats.ts';
import { listMotionFiles, readSource } from '../import/sourceFiles.ts';
import { writeFilesAtomic } from '../io/atomicWrite.ts';
import { canonicalRig } from '../rig/index.ts';
import { UsageError, fileProblem } from './errors.ts';

export const turnsUsage = 'rlanimate turns --source DIR|FILES... --out FILE.json';

/** The command that regenerates the shipped turns file, as its provenance records it. */
export const SHIPPED_TURNS_COMMAND =
  'npx rlanimate turns --source ../shared/mixamo/turn --out public/models/turns.json';

/**
 * Derives turn statistics (import/turnStats.ts) from standing-turn clips into FILE.json: the
 * curves of one clip per class, never the clips themselves. A file that is not a usable turn
 * fails the command, naming it.
 */
export async function turnsCommand(argv: string[]): Promise<string> {
  const { values, positionals } = parseArgs({
    args: argv,
    options: { source: { type: 'string', multiple: true }, out: { type: 'string' } },
    allowPositionals: true,
    strict: true,
  });
  const given = [...(values.source ?? []), ...positionals];
  if (!values.out || given.length === 0) throw new UsageError(`usage: ${turnsUsage}`);
  const paths = listMotionFiles(given);
  if (paths.length === 0)
    throw new UsageError(`no .fbx, .glb or .gltf files in ${given.join(' ')}`);
  const sources = paths.map((p) => {
    const s = readSource(p);
    if ('error' in s) throw new UsageError(`${p}: ${s.error}`);
    return { file: basename(p), bytes: s.bytes };
  });
  const command = `npx rlanimate turns --source ${given.join(' ')} --out ${values.out}`;
  const turns = await turnStatistics(canonicalRig, sources, command);
  try {
    writeFilesAtomic([{ path: values.out, data: JSON.stringify(turns) + '\n' }]);
  } catch (e) {
    const problem = fileProblem(e, values.out);
    if (problem) throw new UsageError(`--out ${values.out}: ${problem}`);
    throw e;
  }
  const lines = turns.classes.map(
    (c) => `  ${c.name}: ${c.angleDeg.toFixed(1)} deg in ${c.seconds.toFixed(3)} s, from ${c.clip}`,
  );
  return [
    `${values.out}: ${turns.classes.length} turn classes from ${sources.length} clips, ` +
      `${TURN_JOINTS.length} joints at ${turns.samples} samples`,
    ...lines,
  ].join('\n');
}
