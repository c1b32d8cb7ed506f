/**
 * The human-readable output of `rlanimate eval`: one table per behaviour (rows the portrayals,
 * columns the metrics' means, the finger error's median), then one block per clip with a line
 * per portrayal.
 */
import type { ClipEvaluation, PortrayalName, PortrayalResult } from '../eval/evaluation.ts';
import { BEHAVIOURS, type Behaviour, type PortrayalMeans } from '../eval/summary.ts';

type Means = Partial<Record<PortrayalName, Partial<Record<Behaviour, PortrayalMeans>>>>;

const fixed = (v: number | undefined, digits: number) =>
  v === undefined || !Number.isFinite(v) ? 'n/a' : v.toFixed(digits);

interface Column {
  head: string;
  digits: number;
  value: (m: PortrayalMeans) => number | undefined;
  only?: 'point' | 'wave';
}

const COLUMNS: Column[] = [
  { head: 'clips', digits: 0, value: (m) => m.clips },
  { head: 'score', digits: 2, value: (m) => m.score },
  { head: 'no penalty', digits: 2, value: (m) => m.scoreWithoutPenalty },
  { head: 'joint cm', digits: 2, value: (m) => m.meanJointErrorCm },
  { head: 'smooth', digits: 2, value: (m) => m.smoothness },
  { head: 'jerk', digits: 1, value: (m) => m.jerk },
  { head: 'finger deg (med)', digits: 1, value: (m) => m.fingerErrorDegMedian, only: 'point' },
  { head: 'swings (min)', digits: 0, value: (m) => m.swingReversalsMin, only: 'wave' },
  {
    head: 'amplitude ratio (med)',
    digits: 2,
    value: (m) => m.swingAmplitudeRatioMedian,
    only: 'wave',
  },
  { head: 'step m', digits: 3, value: (m) => m.maxJointStepM },
  { head: 'penetration m', digits: 3, value: (m) => m.torsoPenetrationM },
];

const NAME_WIDTH = 32;

function table(behaviour: Behaviour, means: Means, portrayals: readonly PortrayalName[]): string[] {
  const rows = portrayals.filter((p) => means[p]?.[behaviour]);
  if (rows.length === 0) return [];
  const columns = COLUMNS.filter((c) => !c.only || behaviour === 'both' || c.only === behaviour);
  const cell = (c: Column, text: string) => text.padStart(Math.max(c.head.length, 7));
  return [
    `${behaviour}`,
    ['portrayal'.padEnd(NAME_WIDTH), ...columns.map((c) => cell(c, c.head))].join('  '),
    ...rows.map((p) =>
      [
        p.padEnd(NAME_WIDTH),
        ...columns.map((c) => cell(c, fixed(c.value(means[p]![behaviour]!), c.digits))),
      ].join('  '),
    ),
    '',
  ];
}

function resultLine(name: PortrayalName, r: PortrayalResult): string {
  const parts = [
    `score ${fixed(r.score, 2).padStart(7)}`,
    `no penalty ${fixed(r.scoreWithoutPenalty, 2).padStart(7)}`,
    `joint ${fixed(r.meanJointErrorCm, 2).padStart(6)} cm`,
    `smooth ${fixed(r.smoothness, 2).padStart(6)}`,
    `jerk ${fixed(r.jerk, 1).padStart(6)}`,
  ];
  if (r.fingerErrorDeg !== undefined)
    parts.push(`finger ${fixed(r.fingerErrorDeg, 1).padStart(5)} deg`);
  if (r.swings) {
    const s = r.swings;
    parts.push(
      `swings ${s.reversals} x ${fixed(s.amplitudeDeg, 1)} deg (clip ${s.reference.reversals} x ${fixed(s.reference.amplitudeDeg, 1)} deg)`,
    );
  }
  const step = r.maxJointStep,
    pen = r.torsoPenetration;
  parts.push(`step ${fixed(step.stepM, 3)} m (frame ${step.frame}, ${step.joint})`);
  parts.push(`penetration ${fixed(pen.depthM, 3)} m (frame ${pen.frame}, ${pen.arm} ${pen.limb})`);
  const from = r.augmentation
    ? `  from ${r.augmentation}`
    : r.source
      ? `  from ${r.source}`
      : r.style
        ? `  style ${r.style}`
        : '';
  return `  ${name.padEnd(NAME_WIDTH)}  ${parts.join('  ')}${from}`;
}

function clipBlock(c: ClipEvaluation, portrayals: readonly PortrayalName[]): string[] {
  const why =
    c.styleFrom === 'own'
      ? 'its own'
      : c.styleFrom === 'nearest'
        ? `of the nearest training clip, ${c.nearest}`
        : `the agent's default; the nearest training clip, ${c.nearest ?? 'none'}, is of none of its styles`;
  return [
    `${c.name}  ${c.type} ${c.arm}, ${c.frames} frames, style ${c.style}: ${why}`,
    ...portrayals.flatMap((p) => (c.results[p] ? [resultLine(p, c.results[p]!)] : [])),
  ];
}

export function evalTables(
  means: Means,
  perClip: readonly ClipEvaluation[],
  portrayals: readonly PortrayalName[],
): string {
  return [
    ...BEHAVIOURS.flatMap((b) => table(b, means, portrayals)),
    ...perClip.flatMap((c) => clipBlock(c, portrayals)),
  ].join('\n');
}
