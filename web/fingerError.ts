/**
 * The pointing error the eye sees, measured on the character on screen through its own bones:
 * on every rendered frame of a point, the world positions of the gesturing hand's visible index
 * finger (its Index1 bone, the base, and Index4, the tip: where a character has no Index4, the
 * tip the binding adds along Index2 to Index3, three/fingerTips.ts); at the hold, the angle between tip - base and target - base, the target the clicked
 * point in the world. The hold is the apex step of the agent's own trace (docs/contract.md,
 * "Metrics"); the frame measured is the rendered one nearest it.
 */
import { Vector3 } from 'three';
import type { Arm, MixamoBinding } from '../src/index.ts';

interface FingerFrame {
  /** The agent's steps taken when the frame was drawn. */
  step: number;
  base: Vector3;
  tip: Vector3;
}

export interface FingerMeasure {
  deg: number;
  /** The apex step, and the step of the frame measured. */
  apexStep: number;
  frameStep: number;
  base: [number, number, number];
  tip: [number, number, number];
  /** The target in the world, as measured against (a gesture's own target is in its agent's frame). */
  target: [number, number, number];
}

/** The frames kept: a gesture of up to 100 s at 30 frames a second. */
const MAX_FRAMES = 3000;

export class FingerProbe {
  private frames: FingerFrame[] = [];
  private target = new Vector3();
  private arm: Arm | null = null;

  /** Starts watching a point at `target` (world) with `arm`. */
  begin(target: Vector3, arm: Arm): void {
    this.frames = [];
    this.target.copy(target);
    this.arm = arm;
  }

  /** Stops watching (a wave, or a point that was refused). */
  clear(): void {
    this.frames = [];
    this.arm = null;
  }

  /** After a frame is drawn: the finger's bones as drawn, at the agent's step. */
  record(binding: MixamoBinding, step: number): void {
    if (!this.arm || this.frames.length >= MAX_FRAMES) return;
    const side = this.arm === 'left' ? 'Left' : 'Right';
    const tipName = binding.missing.includes(`${side}HandIndex4`)
      ? `${side}HandIndex3`
      : `${side}HandIndex4`;
    if (binding.missing.includes(`${side}HandIndex1`) || binding.missing.includes(tipName)) return;
    this.frames.push({
      step,
      base: binding.worldPosition(`${side}HandIndex1`, new Vector3()),
      tip: binding.worldPosition(tipName, new Vector3()),
    });
  }

  /** The error at the drawn frame nearest `apexStep` (the later of two as near); null if none was drawn. */
  measure(apexStep: number): FingerMeasure | null {
    let best: FingerFrame | null = null;
    for (const f of this.frames)
      if (!best || Math.abs(f.step - apexStep) <= Math.abs(best.step - apexStep)) best = f;
    if (!best) return null;
    const finger = best.tip.clone().sub(best.base);
    const toTarget = this.target.clone().sub(best.base);
    if (finger.lengthSq() < 1e-12 || toTarget.lengthSq() < 1e-12) return null;
    return {
      deg: (finger.angleTo(toTarget) * 180) / Math.PI,
      apexStep,
      frameStep: best.step,
      base: best.base.toArray(),
      tip: best.tip.toArray(),
      target: this.target.toArray(),
    };
  }
}
