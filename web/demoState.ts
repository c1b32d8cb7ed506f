/**
 * What the demo's parts share: the stage, the panel and style pickers, the style importer, the
 * finger probe and the replay; the characters and the traces of their gestures; the idle, the
 * agent once loaded, and the last gesture's results.
 */
import {
  canonicalRig as rig,
  urlReader,
  type AgentPool,
  type Arm,
  type ModelReader,
} from '../src/index.ts';
import { cachedReader } from './agentFiles.ts';
import type { Character } from './characters.ts';
import { FingerProbe, type FingerMeasure } from './fingerError.ts';
import type { IdleMotion } from './idle.ts';
import { StyleImporter } from './importStyle.ts';
import { MetricsPanel } from './panel.ts';
import { ClipReplay } from './replay.ts';
import { createStage, type Stage } from './scene.ts';
import { StylePicker } from './stylePicker.ts';

export const MAX_CHARACTERS = 4;
export const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

export interface GestureResult {
  type: 'point' | 'wave';
  arm: Arm;
  frames: number;
  target?: [number, number, number];
  /** The visible finger's error at the hold, measured on the character's bones (fingerError.ts). */
  fingerErrorDeg?: number;
  finger?: FingerMeasure;
  jitterMm?: number;
  interrupted: boolean;
}

export interface DemoState {
  readonly read: ModelReader;
  readonly stage: Stage;
  readonly panel: MetricsPanel;
  readonly pickers: { point: StylePicker; wave: StylePicker };
  readonly importer: StyleImporter;
  readonly probe: FingerProbe;
  readonly replay: ClipReplay;
  readonly characters: Character[];
  /** Per character, the descriptions of the poses its current gesture has stepped to. */
  readonly traces: Float64Array[][];
  idle: IdleMotion | null;
  pool: AgentPool | null;
  /** Whether the pool turns points the last degrees onto their targets (?aim=learned: not). */
  readonly aimCorrection: boolean;
  phase: 'loading' | 'ready' | 'failed';
  lastResult: GestureResult | null;
  /** Frames drawn so far, and the display time (ms) of the last. */
  frame: number;
  frameMs: number;
}

/** The demo on the page's canvas, reading the agent's files from `modelsUrl`. */
export function createDemoState(modelsUrl: string, aimCorrection: boolean): DemoState {
  const read = cachedReader(urlReader(modelsUrl));
  const stage = createStage($('view'));
  const panel = new MetricsPanel();
  const pickers = {
    point: new StylePicker($('point-style'), 'point'),
    wave: new StylePicker($('wave-style'), 'wave'),
  };
  const importer = new StyleImporter(rig, read);
  const probe = new FingerProbe();
  const replay = new ClipReplay(rig, stage.scene, panel);
  return {
    read,
    stage,
    panel,
    pickers,
    importer,
    probe,
    replay,
    characters: [],
    traces: [],
    idle: null,
    pool: null,
    aimCorrection,
    phase: 'loading',
    lastResult: null,
    frame: 0,
    frameMs: 0,
  };
}
