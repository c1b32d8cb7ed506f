/**
 * The demo's frame loop: steps the agents at 30 Hz whatever the display's rate, shows the
 * characters over their idle, draws the stage; and after each agent step records the traces the
 * metrics read, the hand's speed, and the replay's progress.
 */
import { canonicalRig as rig, type GestureAgent } from '../src/index.ts';
import { descriptionPositionOffset } from '../src/tools.ts';
import type { DemoState } from './demoState.ts';

/** Where the left hand's position lies in a description, whose speed the panel shows. */
const HAND = descriptionPositionOffset(rig, 'LeftHand');

export class RenderLoop {
  private last = performance.now();
  private handSpeed = 0;
  private steppedSinceFrame = false;

  constructor(private readonly demo: DemoState) {}

  /** Draws a frame at each of the display's frames from the next on. */
  start(): void {
    requestAnimationFrame(this.tick);
  }

  /** After each agent step: the traces the metrics read, the hand's speed, and the replay. */
  readonly recordStep = (stepped: readonly GestureAgent[]): void => {
    const { characters, traces, pool } = this.demo;
    for (const c of characters) {
      const a = pool!.agents[c.agentIndex];
      if (stepped.includes(a)) traces[c.agentIndex].push(Float64Array.from(a.description));
    }
    const t = traces[0];
    const n = t.length;
    this.handSpeed =
      n > 1
        ? Math.hypot(
            t[n - 1][HAND] - t[n - 2][HAND],
            t[n - 1][HAND + 1] - t[n - 2][HAND + 1],
            t[n - 1][HAND + 2] - t[n - 2][HAND + 2],
          ) * rig.fps
        : 0;
    this.steppedSinceFrame = true;
    if (stepped.includes(pool!.agents[0])) this.demo.replay.step(pool!.agents[0].description);
  };

  private readonly tick = async (now: number): Promise<void> => {
    const demo = this.demo;
    const { stage, panel, characters } = demo;
    const delta = Math.max(0, now - this.last) / 1000; // a frame's timestamp may precede the last reading
    this.last = now;
    if (demo.pool) {
      // The agents step at 30 Hz whatever the display's rate; the characters show the poses
      // interpolated between steps, laid over their idle.
      const t0 = performance.now();
      const steps = await demo.pool.update(delta);
      if (steps > 0 && this.steppedSinceFrame)
        panel.recordStep((performance.now() - t0) / steps, this.handSpeed);
      this.steppedSinceFrame = false;
    }
    for (const c of characters) c.update(delta);
    panel.render();
    stage.controls.update();
    stage.renderer.render(stage.scene, stage.camera);
    demo.frame++;
    demo.frameMs = now;
    const active = demo.pool?.agents[0].active;
    if (active && characters[0]) demo.probe.record(characters[0].binding, active.t);
    requestAnimationFrame(this.tick);
  };
}
