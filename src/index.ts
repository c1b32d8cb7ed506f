/**
 * The package for a page that embeds the agent (`import ... from 'rlanimate'`): load an agent,
 * gesture, show it on a Mixamo character, fit and portray styles, import a clip or an idle.
 * The importer's and metrics' internals, the encodings and the clip format are
 * 'rlanimate/tools' (src/tools.ts); what needs the file system is 'rlanimate/node'.
 */

// The runtime: an agent's files, its pool of agents, their gestures and styles.
export {
  AgentPool,
  GestureAgent,
  type GestureEnd,
  type PointOptions,
  type PoolOptions,
  type WaveOptions,
} from './agent/pool.ts';
export { BODY_RADIUS_M, TURN_THRESHOLD_DEG, toHeadingFrame } from './agent/turning.ts';
export {
  TURN_LEAD_S,
  TURN_MAX_LEAD_DEG,
  TURN_OVERLAP_S,
  TURN_SETTLE_S,
} from './agent/turnMotion.ts';
export { HOLD_PHASE, MAX_HOLD_S, type Hold } from './agent/hold.ts';
export type { PointTarget } from './agent/pointTarget.ts';
export { HEAD_PITCH_LIMIT_DEG, HEAD_YAW_LIMIT_DEG } from './agent/headTurn.ts';
export { defaultModels } from './agent/defaultModels.ts';
export {
  loadModels,
  readManifest,
  urlReader,
  type AgentModels,
  type LoadOptions,
  type ModelReader,
} from './agent/sessions.ts';
export { ManifestError, type AgentManifest, type ManifestStyle } from './agent/manifest.ts';
export { restPoseOf } from './agent/startPose.ts';
export {
  portrayBatch,
  portrayPositions,
  type PortrayOptions,
  type Portrayal,
  type PortrayalRequest,
} from './agent/batchPortrayer.ts';
export { fitStyle, type FitStyleOptions, type StyleFit } from './agent/fitStyle.ts';
export type { StyleEntry, StyleListing } from './agent/styles.ts';
export type { Arm, Gesture, GestureType } from './rig/objective.ts';

// The rig every agent is trained on, and its poses' joint positions.
export { canonicalRig, parseRig, type Rig, type RigFile } from './rig/rig.ts';
export { createPoseBuffers, fkRig, type PoseBuffers } from './rig/fk.ts';

// three.js: the character, gestures over its idle, its own finger.
export * from './three/index.ts';
export { glbProblem } from './three/glbContainer.ts';

// Clips: a Mixamo file as a clip (to fit a style to) or as an idle (to play on any character).
export { clipPoses, type Clip, type ClipLabel, type ClipProvenance } from './data/clip.ts';
export { importFile, type ImportedClip } from './import/importFile.ts';
export { importIdle } from './import/sampleFile.ts';
export { ImportError } from './import/fbxCheck.ts';
