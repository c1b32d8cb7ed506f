/**
 * agent.json, the manifest beside the three ONNX files (DESIGN.md section 4): checked against
 * the rig this library runs on and against the models' own input and output names and shapes.
 */
import type { Rig } from '../rig/rig.ts';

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

import type { HandShapesFile } from './handShape.ts';
import type { RowPart } from './batchRows.ts';

/** The fused step model: one packed `state` row in, one `next` row out, per agent. */
export interface StepEntry extends ModelEntry {
  layout: { state: RowPart[]; next: RowPart[] };
}

export type ModelName = 'portrayal' | 'behaviour' | 'animation';
export const MODEL_NAMES: ModelName[] = ['portrayal', 'behaviour', 'animation'];

export interface AgentManifest {
  format: 'rlanimate-agent';
  formatVersion: number;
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
  };
  codec: { joints: string[]; neutral: number[][]; ranges: number[][] };
  /** The three models, and optionally `step`: all three fused into one graph (one call a frame). */
  models: Record<ModelName, ModelEntry> & { step?: StepEntry };
  training: { meanFrames?: { point?: number; wave?: number }; [key: string]: unknown };
  evaluation: Record<string, unknown>;
  /** Mean finger poses per behaviour and arm (optional: older manifests have none). */
  handShapes?: HandShapesFile;
}

export class ManifestError extends Error {
  override name = 'ManifestError';
}

const EXPECTED: Record<ModelName, { inputs: string[]; outputs: string[] }> = {
  portrayal: { inputs: ['objective'], outputs: ['description'] },
  behaviour: {
    inputs: ['objective', 'description', 'action_prev', 'h_prev', 'g_prev', 'z_prev', 'noise'],
    outputs: ['h', 'g', 'z'],
  },
  animation: { inputs: ['h', 'g', 'z'], outputs: ['alpha', 'beta'] },
};

/** Validates a parsed agent.json for this rig; throws ManifestError naming the problem. */
export function checkManifest(value: unknown, rig: Rig): AgentManifest {
  const m = value as Partial<AgentManifest>;
  if (!m || typeof m !== 'object' || m.format !== 'rlanimate-agent')
    throw new ManifestError('agent.json: not an rlanimate agent manifest');
  if (m.formatVersion !== 1)
    throw new ManifestError(
      `agent.json: format version ${m.formatVersion} is not supported (expected 1)`,
    );
  if (m.rigSha256 !== rig.sha256)
    throw new ManifestError(
      `agent.json: trained for rig ${String(m.rigSha256).slice(0, 12)}, but this library's rig is ${rig.sha256.slice(0, 12)}`,
    );
  const s = m.sizes;
  if (!s || s.objective !== 6 || s.description !== 42 || s.action !== 45)
    throw new ManifestError('agent.json: sizes must be objective 6, description 42, action 45');
  for (const k of ['h', 'g', 'z'] as const)
    if (!Number.isInteger(s[k]) || s[k] < 1)
      throw new ManifestError(`agent.json: size ${k} must be a positive integer`);
  if (m.posteriorInput !== 'portrayal' && m.posteriorInput !== 'previous-real-description')
    throw new ManifestError(
      `agent.json: unknown posteriorInput ${JSON.stringify(m.posteriorInput)}`,
    );
  const c = m.codec;
  if (!c || c.joints?.length !== 15 || c.neutral?.length !== 15 || c.ranges?.length !== 45)
    throw new ManifestError(
      'agent.json: the codec must list 15 joints, 15 neutral rotations and 45 ranges',
    );
  c.joints.forEach((name) => {
    if (!rig.joints.includes(name))
      throw new ManifestError(`agent.json: codec joint '${name}' is not in the rig`);
  });
  for (const name of MODEL_NAMES) {
    const e = m.models?.[name];
    if (!e || typeof e.file !== 'string')
      throw new ManifestError(`agent.json: no entry for ${name}.onnx`);
    const want = EXPECTED[name];
    const names = (xs: TensorSpec[] | undefined) => (xs ?? []).map((x) => x.name).join(',');
    if (names(e.inputs) !== want.inputs.join(','))
      throw new ManifestError(
        `agent.json: ${name} inputs are [${names(e.inputs)}], expected [${want.inputs.join(',')}]`,
      );
    if (names(e.outputs) !== want.outputs.join(','))
      throw new ManifestError(
        `agent.json: ${name} outputs are [${names(e.outputs)}], expected [${want.outputs.join(',')}]`,
      );
  }
  const declared = tensorSizes(m as AgentManifest);
  for (const [key, size] of [
    ['behaviour.h_prev', s.h],
    ['behaviour.g_prev', s.g],
    ['behaviour.z_prev', s.z],
    ['behaviour.action_prev', 45],
    ['portrayal.description', 42],
  ] as const) {
    if (declared[key] !== size)
      throw new ManifestError(
        `agent.json: ${key} has ${declared[key]} features but sizes say ${size}`,
      );
  }
  if (m.models?.step) checkStep(m.models.step, m as AgentManifest);
  return m as AgentManifest;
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
  const { h, g, z } = m.sizes;
  const size: Record<string, number> = {
    objective: 6,
    description: 42,
    action_prev: 45,
    h_prev: h,
    g_prev: g,
    z_prev: z,
    noise: z,
    h,
    g,
    z,
    alpha: 45,
    beta: 45,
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
    throw new ManifestError(
      `agent.json: the fused step model must map one packed row, state, to one, next, with their layout (found [${names(step.inputs)}] to [${names(step.outputs)}])`,
    );
  const want = stepParts(m);
  for (const row of ['state', 'next'] as const) {
    const given = step.layout[row];
    const expected = new Map(want[row].map((p) => [p.name, p.size]));
    const sorted = (xs: string[]) => [...xs].sort().join(',');
    if (sorted(given.map((p) => p.name)) !== sorted([...expected.keys()]))
      throw new ManifestError(
        `agent.json: the step's ${row} row holds [${names(given)}], expected [${[...expected.keys()]}] in any order`,
      );
    for (const p of given)
      if (p.size !== expected.get(p.name))
        throw new ManifestError(
          `agent.json: the step's ${row} row gives ${p.name} ${p.size} numbers, expected ${expected.get(p.name)}`,
        );
    const width = given.reduce((w, p) => w + p.size, 0);
    const tensor = row === 'state' ? step.inputs[0] : step.outputs[0];
    if (Number(tensor.shape[1]) !== width)
      throw new ManifestError(
        `agent.json: the step's ${row} is [B, ${tensor.shape[1]}], but its layout adds up to ${width}`,
      );
  }
}
