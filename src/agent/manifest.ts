/**
 * agent.json, the manifest beside the ONNX files (docs/contract.md section 5): checked against
 * the rig this library runs on, against the cue definitions it computes, and against the models'
 * own input and output names and shapes.
 */
import { ACTION_JOINT_COUNT, ACTION_SIZE, createCodec, type ActionCodec } from '../rig/codec.ts';
import { CUE_SIZE, MAX_NEARNESS, NEAR_M, TEMPO_FRAMES } from '../rig/cues.ts';
import { DESCRIPTION_SIZE } from '../rig/description.ts';
import { OBJECTIVE_SIZE } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';
import type { RowPart } from './batchRows.ts';
import type { HandShapesFile } from './handShape.ts';
import { ManifestError } from './manifestError.ts';
import { styleProblem, type GestureType, type StyleEntry } from './styles.ts';

export { ManifestError } from './manifestError.ts';

export const FORMAT_VERSION = 2;

export interface TensorSpec {
  name: string;
  shape: (string | number)[];
}

export interface ModelEntry {
  file: string;
  sha256: string;
  opset: number;
  inputs: TensorSpec[];
  outputs: TensorSpec[];
}

/** The fused step model: one packed `state` row in, one `next` row out, per agent. */
export interface StepEntry extends ModelEntry {
  layout: { state: RowPart[]; next: RowPart[] };
}

export type ModelName = 'portrayal' | 'behaviour' | 'animation';
export const MODEL_NAMES: ModelName[] = ['portrayal', 'behaviour', 'animation'];

export type ConditionPartName = 'style' | 'start' | 'cues';

export interface ManifestStyle extends StyleEntry {
  vector: number[];
  clips?: unknown[];
  /** Mean distance (cm) of its portrayals from each other style's of the same gesture. */
  distancesCm?: Record<string, number>;
  /** What a viewer sees of it, averaged over the same portrayals (docs/contract.md). */
  measures?: Record<string, number>;
}

export interface AgentManifest {
  format: 'rlanimate-agent';
  formatVersion: typeof FORMAT_VERSION;
  rigSha256: string;
  fps: number;
  variant: string;
  mode: string;
  posteriorInput: 'portrayal' | 'previous-real-description';
  sizes: {
    objective: number;
    description: number;
    action: number;
    h: number;
    g: number;
    z: number;
    condition: number;
    style: number;
  };
  /** c = [style, start, cues] in the order of `layout`, and the constants of the cues. */
  condition: {
    layout: { name: ConditionPartName; size: number }[];
    cues: { nearM: number; maxNearness: number; tempoFrames: number };
  };
  codec: { joints: string[]; neutral: number[][]; ranges: number[][] };
  /** The default start pose, local rotations [J][4]: a real idle stance. */
  restPose: number[][];
  styles: ManifestStyle[];
  defaultStyles: Partial<Record<GestureType, string>>;
  /** The three models, and optionally `step`: all three fused into one graph (one call a frame). */
  models: Record<ModelName, ModelEntry> & { step?: StepEntry };
  training: { meanFrames?: { point?: number; wave?: number }; [key: string]: unknown };
  evaluation: Record<string, unknown>;
  /** Mean finger poses per behaviour and arm (optional). */
  handShapes?: HandShapesFile;
}

const EXPECTED: Record<ModelName, { inputs: string[]; outputs: string[] }> = {
  portrayal: { inputs: ['objective', 'condition'], outputs: ['description'] },
  behaviour: {
    inputs: [
      'objective',
      'condition',
      'description',
      'action_prev',
      'h_prev',
      'g_prev',
      'z_prev',
      'noise',
    ],
    outputs: ['h', 'g', 'z'],
  },
  animation: { inputs: ['h', 'g', 'z', 'start'], outputs: ['alpha', 'beta'] },
};

function fail(message: string): never {
  throw new ManifestError(`agent.json: ${message}`);
}

/** Validates a parsed agent.json for this rig; throws ManifestError naming the problem. */
export function checkManifest(value: unknown, rig: Rig): AgentManifest {
  const m = value as Partial<AgentManifest>;
  if (!m || typeof m !== 'object' || m.format !== 'rlanimate-agent')
    fail('not an rlanimate agent manifest');
  if ((m.formatVersion as number) === 1)
    fail(
      'format version 1 predates the condition input (style, start pose and cues) of format 2; re-export the agent with python -m rlanimate.export',
    );
  if (typeof m.formatVersion !== 'number')
    fail(
      `formatVersion must be a number (${FORMAT_VERSION}), not ${typeof m.formatVersion} ${JSON.stringify(m.formatVersion)}`,
    );
  if (m.formatVersion !== FORMAT_VERSION)
    fail(`format version ${m.formatVersion} is not supported (expected ${FORMAT_VERSION})`);
  if (typeof m.fps !== 'number')
    fail(`fps must be a number (the models' rate, ${rig.fps}), not ${JSON.stringify(m.fps)}`);
  if (m.fps !== rig.fps)
    fail(
      `fps is ${m.fps}, but the models were trained at the rig's ${rig.fps} steps a second: the runtime steps them at that rate whatever the display's`,
    );
  checkTraining(m.training);
  if (m.rigSha256 !== rig.sha256)
    fail(
      `trained for rig ${String(m.rigSha256).slice(0, 12)}, but this library's rig is ${rig.sha256.slice(0, 12)}`,
    );
  const s = m.sizes;
  if (
    !s ||
    s.objective !== OBJECTIVE_SIZE ||
    s.description !== DESCRIPTION_SIZE ||
    s.action !== ACTION_SIZE
  )
    fail(
      `sizes must be the rig's layout: objective ${OBJECTIVE_SIZE}, description ${DESCRIPTION_SIZE}, action ${ACTION_SIZE}`,
    );
  for (const k of ['h', 'g', 'z'] as const)
    if (!Number.isInteger(s![k]) || s![k] < 1) fail(`size ${k} must be a positive integer`);
  for (const k of ['condition', 'style'] as const)
    if (!Number.isInteger(s![k]) || s![k] < 0) fail(`size ${k} must be an integer >= 0`);
  if (m.posteriorInput !== 'portrayal' && m.posteriorInput !== 'previous-real-description')
    fail(`unknown posteriorInput ${JSON.stringify(m.posteriorInput)}`);
  const c = m.codec;
  const k = ACTION_JOINT_COUNT;
  if (!c || c.joints?.length !== k || c.neutral?.length !== k || c.ranges?.length !== ACTION_SIZE)
    fail(`the codec must list ${k} joints, ${k} neutral rotations and ${ACTION_SIZE} ranges`);
  c!.joints.forEach((name) => {
    if (!rig.joints.includes(name)) fail(`codec joint '${name}' is not in the rig`);
  });
  checkCondition(m as AgentManifest);
  checkRestPose(m.restPose, rig);
  checkStyles(m as AgentManifest);
  checkModelNames(m as AgentManifest);
  if (m.models?.step !== undefined) checkEntry('step', m.models.step);
  const declared = tensorSizes(m as AgentManifest);
  for (const [key, size] of [
    ['behaviour.h_prev', s!.h],
    ['behaviour.g_prev', s!.g],
    ['behaviour.z_prev', s!.z],
    ['behaviour.action_prev', ACTION_SIZE],
    ['behaviour.condition', s!.condition],
    ['portrayal.condition', s!.condition],
    ['portrayal.description', DESCRIPTION_SIZE],
    ['animation.start', ACTION_SIZE],
  ] as const) {
    if (declared[key] !== size) fail(`${key} has ${declared[key]} features but sizes say ${size}`);
  }
  if (m.models?.step !== undefined) checkStep(m.models.step, m as AgentManifest);
  return m as AgentManifest;
}

function checkTraining(training: unknown): void {
  if (!training || typeof training !== 'object' || Array.isArray(training))
    fail("training is missing: the run's record (python -m rlanimate.export writes it)");
  const mean = (training as AgentManifest['training']).meanFrames;
  if (mean === undefined) return;
  if (!mean || typeof mean !== 'object') fail('training.meanFrames must be an object');
  for (const type of ['point', 'wave'] as const) {
    const n = mean[type];
    if (n !== undefined && !(typeof n === 'number' && Number.isFinite(n) && n >= 2 && n <= 3000))
      fail(
        `training.meanFrames.${type} must be a number of frames from 2 to 3000, not ${JSON.stringify(n)}`,
      );
  }
}

function checkEntry(name: string, e: Partial<ModelEntry> | undefined): void {
  if (!e || typeof e !== 'object') fail(`models.${name} is missing`);
  if (typeof e.file !== 'string' || e.file === '') fail(`models.${name}.file must be a file name`);
  if (typeof e.sha256 !== 'string' || !/^[0-9a-f]{64}$/.test(e.sha256))
    fail(`models.${name}.sha256 must be the file's sha256, 64 hex digits`);
  for (const side of ['inputs', 'outputs'] as const) {
    const list = e[side];
    if (!Array.isArray(list)) fail(`models.${name}.${side} must be a list of tensors`);
    list.forEach((t, k) => {
      if (!t || typeof t.name !== 'string' || !Array.isArray(t.shape) || t.shape.length !== 2)
        fail(`models.${name}.${side}[${k}] must have a name and a shape [batch, features]`);
      if (!Number.isInteger(t.shape[1]) || (t.shape[1] as number) < 1)
        fail(`models.${name}.${side}[${k}].shape[1] must be a positive integer`);
    });
  }
}

function checkCondition(m: AgentManifest): void {
  const layout = m.condition?.layout;
  if (!Array.isArray(layout)) fail('condition.layout is missing');
  const want: Record<ConditionPartName, number> = {
    style: m.sizes.style,
    start: ACTION_SIZE,
    cues: CUE_SIZE,
  };
  const names = layout.map((p) => p?.name);
  if ([...names].sort().join(',') !== 'cues,start,style')
    fail(`condition.layout holds [${names}], expected style, start and cues once each`);
  for (const p of layout)
    if (p.size !== want[p.name])
      fail(`condition.layout gives ${p.name} ${p.size} numbers, expected ${want[p.name]}`);
  const width = layout.reduce((w, p) => w + p.size, 0);
  if (width !== m.sizes.condition)
    fail(`condition.layout adds up to ${width}, but sizes.condition is ${m.sizes.condition}`);
  // The runtime computes the cues itself: an agent trained on other constants would read them wrongly.
  const cues = m.condition.cues ?? ({} as AgentManifest['condition']['cues']);
  for (const [key, mine] of [
    ['nearM', NEAR_M],
    ['maxNearness', MAX_NEARNESS],
    ['tempoFrames', TEMPO_FRAMES],
  ] as const)
    if (cues[key] !== mine)
      fail(
        `condition.cues.${key} is ${cues[key]}, but this library computes the cues with ${mine}`,
      );
}

function checkRestPose(pose: unknown, rig: Rig): void {
  const joints = rig.joints.length;
  if (!Array.isArray(pose) || pose.length !== joints)
    fail(`restPose must hold ${joints} rotations, one per rig joint`);
  (pose as unknown[]).forEach((q, j) => {
    const ok =
      Array.isArray(q) && q.length === 4 && q.every((v) => typeof v === 'number' && isFinite(v));
    const norm = ok ? Math.hypot(...(q as number[])) : NaN;
    if (!(Math.abs(norm - 1) < 1e-4))
      fail(`restPose[${j}] (${rig.joints[j]}) is not a unit rotation [w, x, y, z]`);
  });
}

function checkStyles(m: AgentManifest): void {
  if (!Array.isArray(m.styles)) fail('styles is missing');
  const types = new Map<string, GestureType>();
  m.styles.forEach((style, k) => {
    const problem = styleProblem(style, m.sizes.style);
    if (problem) fail(`styles[${k}] ${problem}`);
    if (types.has(style.name)) fail(`styles[${k}]: the name '${style.name}' is used twice`);
    types.set(style.name, style.type);
    if (style.label !== undefined && typeof style.label !== 'string')
      fail(`styles[${k}].label must be a string`);
  });
  m.styles.forEach((style, k) => {
    const to = style.shownAs?.style;
    if (style.shownAs === undefined) return;
    if (types.get(to!) !== style.type || m.styles.some((o) => o.name === to && o.shownAs))
      fail(`styles[${k}].shownAs names '${to}', which is not a listed ${style.type} style`);
  });
  const defaults = m.defaultStyles;
  if (!defaults || typeof defaults !== 'object') fail('defaultStyles is missing');
  for (const type of ['point', 'wave'] as const) {
    const name = defaults[type];
    if (name === undefined) {
      if ([...types.values()].includes(type)) fail(`defaultStyles.${type} is missing`);
      continue;
    }
    if (!types.has(name)) fail(`defaultStyles.${type} names '${name}', which is not in styles`);
    if (types.get(name) !== type)
      fail(`defaultStyles.${type} names '${name}', a ${types.get(name)} style`);
  }
}

function checkModelNames(m: AgentManifest): void {
  const names = (xs: TensorSpec[] | undefined) => (xs ?? []).map((x) => x.name).join(',');
  if (!m.models || typeof m.models !== 'object') fail('models is missing');
  for (const name of MODEL_NAMES) {
    const e = m.models[name];
    if (!e || typeof e.file !== 'string') fail(`no entry for ${name}.onnx`);
    checkEntry(name, e);
    const want = EXPECTED[name];
    if (names(e.inputs) !== want.inputs.join(','))
      fail(`${name} inputs are [${names(e.inputs)}], expected [${want.inputs.join(',')}]`);
    if (names(e.outputs) !== want.outputs.join(','))
      fail(`${name} outputs are [${names(e.outputs)}], expected [${want.outputs.join(',')}]`);
  }
}

/** The action codec the agent was trained with. */
export function manifestCodec(m: AgentManifest, rig: Rig): ActionCodec {
  return createCodec(
    Int32Array.from(m.codec.joints, (j) => rig.index(j)),
    m.codec.neutral.flat(),
    m.codec.ranges.flat(),
  );
}

/** A gesture's length when none is given: the training clips' mean per behaviour. */
export function defaultFrames(m: AgentManifest): { point: number; wave: number } {
  const mean = m.training.meanFrames ?? {};
  return { point: Math.round(mean.point ?? 75), wave: Math.round(mean.wave ?? 100) };
}

/** The feature size the manifest gives each tensor name. */
export function tensorSizes(m: AgentManifest): Record<string, number> {
  const out: Record<string, number> = {};
  for (const name of [...MODEL_NAMES, 'step'] as const) {
    const entry = m.models[name];
    if (!entry) continue;
    for (const t of [...entry.inputs, ...entry.outputs])
      out[`${name}.${t.name}`] = Number(t.shape[1]);
  }
  return out;
}

/** The parts a step's `state` and `next` rows must hold, and each one's size. */
export function stepParts(m: AgentManifest): { state: RowPart[]; next: RowPart[] } {
  const { h, g, z, condition } = m.sizes;
  const size: Record<string, number> = {
    objective: OBJECTIVE_SIZE,
    condition,
    description: DESCRIPTION_SIZE,
    action_prev: ACTION_SIZE,
    h_prev: h,
    g_prev: g,
    z_prev: z,
    noise: z,
    h,
    g,
    z,
    alpha: ACTION_SIZE,
    beta: ACTION_SIZE,
  };
  const portrayal = m.posteriorInput === 'portrayal';
  const parts = (names: string[]) => names.map((name) => ({ name, size: size[name] }));
  return {
    state: parts(EXPECTED.behaviour.inputs.filter((n) => n !== 'description' || !portrayal)),
    next: parts([
      ...(portrayal ? ['description'] : []),
      ...EXPECTED.behaviour.outputs,
      ...EXPECTED.animation.outputs,
    ]),
  };
}

function checkStep(step: StepEntry, m: AgentManifest): void {
  const names = (xs: { name: string }[] | undefined) => (xs ?? []).map((x) => x.name).join(',');
  if (
    typeof step.file !== 'string' ||
    names(step.inputs) !== 'state' ||
    names(step.outputs) !== 'next' ||
    !Array.isArray(step.layout?.state) ||
    !Array.isArray(step.layout?.next)
  )
    fail(
      `the fused step model must map one packed row, state, to one, next, with their layout (found [${names(step.inputs)}] to [${names(step.outputs)}])`,
    );
  const want = stepParts(m);
  for (const row of ['state', 'next'] as const) {
    const given = step.layout[row];
    const expected = new Map(want[row].map((p) => [p.name, p.size]));
    const sorted = (xs: string[]) => [...xs].sort().join(',');
    if (sorted(given.map((p) => p.name)) !== sorted([...expected.keys()]))
      fail(
        `the step's ${row} row holds [${names(given)}], expected [${[...expected.keys()]}] in any order`,
      );
    for (const p of given)
      if (p.size !== expected.get(p.name))
        fail(
          `the step's ${row} row gives ${p.name} ${p.size} numbers, expected ${expected.get(p.name)}`,
        );
    const width = given.reduce((w, p) => w + p.size, 0);
    const tensor = row === 'state' ? step.inputs[0] : step.outputs[0];
    if (Number(tensor.shape[1]) !== width)
      fail(`the step's ${row} is [B, ${tensor.shape[1]}], but its layout adds up to ${width}`);
  }
}
