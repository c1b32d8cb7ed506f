/**
 * `rlanimate bench`: agent step latency for 1, 8 and 64 agents through onnxruntime-web in Node;
 * the bound character's update; and, as the baseline, a three.js AnimationMixer playing a canned
 * clip on the same character; then the same comparison for a crowd of 64 characters. Every
 * figure is a median (and p99) over repeated runs.
 */
import { cpus } from 'node:os';
import { AnimationClip, AnimationMixer, QuaternionKeyframeTrack } from 'three';
import { AgentPool } from '../agent/pool.ts';
import { MODEL_NAMES, type AgentManifest } from '../agent/manifest.ts';
import { ManifestError } from '../agent/manifestError.ts';
import type { ModelReader } from '../agent/sessions.ts';
import { clipPoses } from '../data/clip.ts';
import { proceduralWave } from '../data/procedural/generate.ts';
import type { Rig } from '../rig/rig.ts';
import { MixamoBinding } from '../three/MixamoBinding.ts';
import { createMannequin } from '../three/mannequin.ts';
import { timeAsync, timeSync, type Timing } from './timing.ts';

export interface BenchResult {
  machine: string;
  node: string;
  /** Fused step model (one onnxruntime call a frame), by pool size. */
  agentStep: Record<string, Timing & { perAgentMedian: number }>;
  /** The onnxruntime call alone, by pool size: the rest of a step is codec, FK and layers. */
  modelCall: Record<string, Timing>;
  /**
   * The same with the three model files (three calls a frame), one agent; null where the models
   * have no fused step model or the folder lacks the three files.
   */
  agentStepThreeFiles: Timing | null;
  binding: Timing;
  learnedFrame: Timing;
  mixerFrame: Timing;
  ratioLearnedToMixer: number;
  /** The same comparison for a crowd: each character its own agent (one pool, one call a frame)
   * and binding, against each its own mixer playing the canned clip. Per frame, all of them. */
  crowd: {
    characters: number;
    learnedFrame: Timing;
    mixerFrame: Timing;
    ratioLearnedToMixer: number;
  };
}

/** The canned clip: poses baked through the binding onto the character's bones. */
function bakeCannedClip(rig: Rig, binding: MixamoBinding, poses: Float64Array[]): AnimationClip {
  const bones = binding.joints.map((j) => j.bone);
  const times = poses.map((_, i) => i / rig.fps);
  const values = bones.map(() => [] as number[]);
  for (const pose of poses) {
    binding.update(pose);
    bones.forEach((b, k) =>
      values[k].push(b.quaternion.x, b.quaternion.y, b.quaternion.z, b.quaternion.w),
    );
  }
  return new AnimationClip(
    'canned wave',
    times[times.length - 1],
    // By uuid: PropertyBinding does not accept the colon of `mixamorig:` names.
    bones.map((b, k) => new QuaternionKeyframeTrack(`${b.uuid}.quaternion`, times, values[k])),
  );
}

const CROWD = 64;

const threeFiles = (m: AgentManifest) => MODEL_NAMES.map((name) => m.models[name].file);

/** Whether `read` has every one of `files` (a reader reports a missing one as a ManifestError). */
async function readsAll(read: ModelReader, files: string[]): Promise<boolean> {
  try {
    for (const file of files) await read(file);
    return true;
  } catch (e) {
    if (e instanceof ManifestError) return false;
    throw e;
  }
}

export async function runBench(read: ModelReader, rig: Rig, runs = 400): Promise<BenchResult> {
  const agentStep: BenchResult['agentStep'] = {};
  const modelCall: BenchResult['modelCall'] = {};
  const timeSteps = async (n: number, fused: boolean) => {
    const pool = await AgentPool.load(read, rig, { size: n, fused });
    const restart = () =>
      pool.agents.forEach(
        (a) => a.busy || a.wave({ arm: 'right', exaggeration: 0.5, frames: 3000 }),
      );
    restart();
    return {
      fusedModel: pool.fused,
      // A long warm-up: the first few hundred calls of a process still JIT-compile and settle.
      timing: await timeAsync(runs, 400, async () => {
        restart();
        await pool.step();
      }),
      modelCall: await timeAsync(runs, 100, () => pool.inferOnly()),
    };
  };
  // The process's first seconds of onnxruntime calls carry a tail of their own (V8 tiers the
  // wasm code up in the background): step one throwaway pool through them first, so every block
  // below measures the steady state, the first one included.
  const warm = await AgentPool.load(read, rig, { size: 1 });
  for (const started = performance.now(); performance.now() - started < 3000;) {
    if (!warm.agents[0].busy)
      warm.agents[0].wave({ arm: 'right', exaggeration: 0.5, frames: 3000 });
    await warm.step();
  }
  let fusedModel = false;
  for (const n of [1, 8, 64]) {
    const r = await timeSteps(n, true);
    fusedModel = r.fusedModel;
    agentStep[String(n)] = { ...r.timing, perAgentMedian: r.timing.median / n };
    modelCall[String(n)] = r.modelCall;
  }
  // The baseline for the fused model, in the same run, where the folder has the three files
  // (the installed package ships step.onnx alone).
  const agentStepThreeFiles =
    fusedModel && (await readsAll(read, threeFiles(warm.manifest)))
      ? (await timeSteps(1, false)).timing
      : null;

  // The same character for both: the default mannequin.
  const character = createMannequin(rig);
  const binding = new MixamoBinding(rig, character);
  const poses = clipPoses(rig, proceduralWave(rig, 1, 0, 'right', 0.6));
  let f = 0;
  const bindingTime = timeSync(runs * 5, 50, () => {
    binding.update(poses[f++ % poses.length]);
    character.updateMatrixWorld(true);
  });

  const pool = await AgentPool.load(read, rig, { size: 1 });
  // A display frame at the models' rate: the clock owes one step, and the binding shows the
  // agent's displayPose (what an app's render loop does).
  const frame = 1 / rig.fps;
  const learnedFrame = await timeAsync(runs, 30, async () => {
    const a = pool.agents[0];
    if (!a.busy) a.wave({ arm: 'right', exaggeration: 0.6, frames: 3000 });
    await pool.update(frame);
    binding.update(a.displayPose);
    character.updateMatrixWorld(true);
  });

  const mixer = new AnimationMixer(character);
  mixer.clipAction(bakeCannedClip(rig, binding, poses)).play();
  const mixerFrame = timeSync(runs * 5, 50, () => {
    mixer.update(1 / rig.fps);
    character.updateMatrixWorld(true);
  });

  const crowd = Array.from({ length: CROWD }, () => {
    const c = createMannequin(rig);
    return { character: c, binding: new MixamoBinding(rig, c) };
  });
  const crowdPool = await AgentPool.load(read, rig, { size: CROWD });
  const crowdLearned = await timeAsync(runs, 30, async () => {
    for (const a of crowdPool.agents)
      if (!a.busy) a.wave({ arm: 'right', exaggeration: 0.6, frames: 3000 });
    await crowdPool.update(frame);
    crowd.forEach((c, i) => {
      c.binding.update(crowdPool.agents[i].displayPose);
      c.character.updateMatrixWorld(true);
    });
  });
  const mixers = crowd.map((c) => {
    const m = new AnimationMixer(c.character);
    m.clipAction(bakeCannedClip(rig, c.binding, poses)).play();
    return m;
  });
  const crowdMixer = timeSync(runs, 30, () =>
    crowd.forEach((c, i) => {
      mixers[i].update(1 / rig.fps);
      c.character.updateMatrixWorld(true);
    }),
  );

  const cpu = cpus();
  return {
    machine: `${cpu[0]?.model ?? 'unknown CPU'} x${cpu.length}`,
    node: process.version,
    agentStep,
    modelCall,
    agentStepThreeFiles,
    binding: bindingTime,
    learnedFrame,
    mixerFrame,
    ratioLearnedToMixer: learnedFrame.median / mixerFrame.median,
    crowd: {
      characters: CROWD,
      learnedFrame: crowdLearned,
      mixerFrame: crowdMixer,
      ratioLearnedToMixer: crowdLearned.median / crowdMixer.median,
    },
  };
}

export function formatBench(r: BenchResult): string {
  const ms = (t: Timing) =>
    `${t.median.toFixed(3)} ms median, ${t.p99.toFixed(3)} ms p99 (${t.runs} runs)`;
  return [
    `machine: ${r.machine}, node ${r.node}`,
    ...Object.entries(r.agentStep).map(
      ([n, t]) =>
        `agent step, ${n.padStart(2)} agents${r.agentStepThreeFiles ? ' (fused step model)' : ''}: ${ms(t)}; ${t.perAgentMedian.toFixed(3)} ms per agent`,
    ),
    ...Object.entries(r.modelCall).map(
      ([n, t]) => `  of which the onnxruntime call, ${n.padStart(2)} agents: ${ms(t)}`,
    ),
    ...(r.agentStepThreeFiles
      ? [`agent step,  1 agent, three model files (no fused step): ${ms(r.agentStepThreeFiles)}`]
      : []),
    `binding update (mannequin): ${ms(r.binding)}`,
    `learned frame (1 agent update of one step + binding): ${ms(r.learnedFrame)}`,
    `AnimationMixer frame (canned clip, same character): ${ms(r.mixerFrame)}`,
    `learned / mixer: ${r.ratioLearnedToMixer.toFixed(1)}x`,
    `crowd of ${r.crowd.characters}, learned frame (one pool update of one step + ${r.crowd.characters} bindings): ${ms(r.crowd.learnedFrame)}`,
    `crowd of ${r.crowd.characters}, AnimationMixer frame (${r.crowd.characters} mixers): ${ms(r.crowd.mixerFrame)}`,
    `crowd of ${r.crowd.characters}, learned / mixer: ${r.crowd.ratioLearnedToMixer.toFixed(1)}x`,
  ].join('\n');
}
