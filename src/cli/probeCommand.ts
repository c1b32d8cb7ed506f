/**
 * `rlanimate probe`: what an agent does where no clip says what it should (src/eval/probe.ts):
 * pointing at random targets, waving at fixed exaggerations, gestures at 0.4x and 1.5x length.
 */
import { strictNumber } from './strictNumber.ts';
import { parseArgs } from 'node:util';
import { directoryReader } from '../agent/nodeReader.ts';
import { loadModels, type AgentModels } from '../agent/sessions.ts';
import { MAX_PROBE_TARGETS, probe, type ProbeResult } from '../eval/probe.ts';
import { canonicalRig } from '../rig/index.ts';
import { commandLine } from './commandLine.ts';
import { UsageError } from './errors.ts';

export const probeUsage = `rlanimate probe --models DIR [--targets 100 (1 to ${MAX_PROBE_TARGETS})] [--seed 1] [--json]`;

function positiveInteger(
  value: string | undefined,
  name: string,
  fallback: number,
  most = Number.MAX_SAFE_INTEGER,
): number {
  if (value === undefined) return fallback;
  const n = strictNumber(value);
  if (!Number.isInteger(n) || n < 1 || n > most)
    throw new UsageError(
      most < Number.MAX_SAFE_INTEGER
        ? `--${name} must be an integer from 1 to ${most}, not '${value}'`
        : `--${name} must be a positive integer, not '${value}'`,
    );
  return n;
}

function table(r: ProbeResult): string {
  const f = (x: number | null, d = 1) => (x === null || !Number.isFinite(x) ? '–' : x.toFixed(d));
  const lines = [
    `pointing at ${r.pointingAll.targets / Math.max(1, r.pointing.length)} random targets per style (seed ${r.seed}), from the rest pose, aim correction off`,
    'style                                  median deg   max deg   near (<0.7 m)   near median deg',
  ];
  for (const p of r.pointing)
    lines.push(
      `${p.style.padEnd(38)} ${f(p.medianDeg).padStart(10)} ${f(p.maxDeg).padStart(9)} ${String(p.near).padStart(15)} ${f(p.nearMedianDeg).padStart(17)}`,
    );
  lines.push(
    `${'all'.padEnd(38)} ${f(r.pointingAll.medianDeg).padStart(10)} ${''.padStart(9)} ${String(r.pointingAll.near).padStart(15)} ${f(r.pointingAll.nearMedianDeg).padStart(17)}`,
  );
  const a = r.pointingAll;
  lines.push(
    '',
    'finger median deg by distance from the shoulder and by side (all styles):',
    `  ${Object.entries(a.bands)
      .map(([band, g]) => `${band} m ${f(g.medianDeg)} (${g.targets})`)
      .join(', ')}`,
    `  own side ${f(a.sides.own.medianDeg)} (${a.sides.own.targets}), across the body ${f(a.sides.across.medianDeg)} (${a.sides.across.targets})`,
    `hold drift ${f(a.holdDriftCm.median)} cm median, ${f(a.holdDriftCm.max)} cm at most; hand in the head ${f(a.handHeadPenetrationCm)} cm at most`,
    `aim correction on (${r.aimed.targets} targets, the default style): finger ${f(r.aimed.fingerDeg.median)} deg median, ${f(r.aimed.fingerDeg.max)} at most; fingertip speed spike ${f(r.aimed.speedSpike.median, 2)} median, ${f(r.aimed.speedSpike.max, 2)} at most`,
  );
  lines.push(
    '',
    "waves: swings (reversals of at least 8 degrees), their mean amplitude, the wrist's side-to-side travel and the hand's least gap to the head",
  );
  for (const w of r.waves)
    lines.push(
      `${w.style.padEnd(38)} ${w.arm.padEnd(5)} exaggeration ${w.exaggeration.toFixed(1)}: ${w.reversals} reversals, ${f(w.amplitudeDeg)} deg, travel ${f(w.wristTravelCm)} cm, face clearance ${f(w.faceClearanceCm)} cm`,
    );
  lines.push(
    '',
    'durations: the largest joint step and torso penetration over the gestures at each length',
  );
  for (const d of r.durations)
    lines.push(
      `${d.scale}x ${d.type.padEnd(5)} ${d.style.padEnd(38)} ${d.gestures} gestures: step ${f(d.maxJointStepM, 3)} m, penetration ${f(d.torsoPenetrationM * 100)} cm`,
    );
  return lines.join('\n');
}

export async function probeCommand(argv: string[]): Promise<string> {
  const { values } = parseArgs({
    args: argv,
    options: {
      models: { type: 'string' },
      targets: { type: 'string' },
      seed: { type: 'string' },
      json: { type: 'boolean', default: false },
    },
    strict: true,
  });
  if (!values.models) throw new UsageError(`usage: ${probeUsage}`);
  const targets = positiveInteger(values.targets, 'targets', 100, MAX_PROBE_TARGETS);
  const seed = positiveInteger(values.seed, 'seed', 1);
  let models: AgentModels;
  try {
    models = await loadModels(directoryReader(values.models), canonicalRig);
  } catch (e) {
    throw new UsageError(`--models ${values.models}: ${(e as Error).message}`);
  }
  const result = await probe(models, canonicalRig, { targets, seed });
  return values.json
    ? JSON.stringify({ command: commandLine('probe', argv), ...result }, null, 1)
    : table(result);
}
