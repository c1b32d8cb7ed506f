/**
 * The demo's characters: adding one in the next slot, putting a loaded model in one's place,
 * what starts a character's gestures, and the idle they all play.
 */
import { Group, type Object3D } from 'three';
import { canonicalRig as rig, type GestureAgent } from '../src/index.ts';
import { Character, mannequinModel } from './characters.ts';
import type { DemoState } from './demoState.ts';
import type { IdleMotion } from './idle.ts';

/** Adds a character in the holder's slot; throws (adding nothing) where the model cannot be used. */
export function addCharacter(
  demo: DemoState,
  model = mannequinModel(rig),
  label = 'mannequin',
): Character {
  const { characters, pool } = demo;
  const index = characters.length;
  const holder = new Group();
  holder.position.set(index * 1.1 * (index % 2 ? -1 : 1), 0, -0.3 * index);
  const c = new Character(rig, holder, model, index, label, demo.idle!);
  demo.stage.scene.add(holder);
  if (pool) c.attach(pool.agents[index], demo.aimCorrection);
  characters.push(c);
  demo.traces.push([]);
  return c;
}

/** Puts `model` in character `index`'s place; the old one stays where the new one cannot be used. */
export function replaceCharacter(
  demo: DemoState,
  index: number,
  model: Object3D,
  label: string,
): void {
  const old = demo.characters[index];
  let c: Character;
  try {
    c = new Character(rig, old.holder, model, index, label, demo.idle!);
  } catch (e) {
    throw new Error(`${label} cannot be used as a character: ${(e as Error).message}`);
  }
  old.remove();
  if (demo.pool) c.attach(demo.pool.agents[index], demo.aimCorrection);
  demo.characters[index] = c;
}

/** What starts a character's gestures: its idle layer once the agent is loaded. */
export function gesturer(demo: DemoState, c: Character): Pick<GestureAgent, 'point' | 'wave'> {
  return c.layer ?? demo.pool!.agents[c.agentIndex];
}

export function useIdle(demo: DemoState, motion: IdleMotion): void {
  demo.idle = motion;
  for (const c of demo.characters) c.setIdle(motion);
  demo.panel.setIdle(motion.name);
}
