/**
 * What the demo does with a file it is given: a Mixamo clip becomes a style (fitted, selected and
 * replayed), an idle clip becomes the characters' idle, a character file replaces character 0.
 */
import { canonicalRig as rig } from '../src/index.ts';
import { parseCharacter } from './characters.ts';
import { replaceCharacter, useIdle } from './demoCharacters.ts';
import { startReplay } from './demoGestures.ts';
import type { DemoState } from './demoState.ts';
import { idleFromFile } from './idle.ts';
import { status } from './panel.ts';
import { readableStyle } from './stylePicker.ts';

/** Imports a clip, fits its style, selects it, and replays the clip in it. */
export async function importClipStyle(demo: DemoState, file: File): Promise<void> {
  const { pool, panel } = demo;
  if (!pool) return status('The agent is still loading: import the clip once it is ready.', true);
  try {
    const s = await demo.importer.importStyle(file, pool, {
      stage: (text) => status(text, false, true),
      fraction: (f) => panel.setProgress(f),
    });
    const l = s.clip.label;
    demo.pickers[l.type].addAndSelect(s.name);
    panel.setFit(s.fit.score);
    const what =
      l.type === 'point'
        ? `pointing, ${l.arm} arm, target [${l.target.map((v) => v.toFixed(2)).join(', ')}]`
        : `waving, ${l.arm} arm`;
    const flags = s.imported.flags.map((f) => f.reason).join('; ');
    await startReplay(demo, s.clip, s.name);
    status(
      `Imported ${file.name} (${what}, ${l.frames} frames${flags ? '; ' + flags : ''}). ` +
        `Its style fits with score ${s.fit.score.toFixed(2)} (nearest known style ` +
        `${readableStyle(s.fit.nearest)}: ${s.fit.scores[s.fit.nearest].toFixed(2)}) and is ` +
        `selected: ${l.type === 'point' ? 'click anywhere to point' : 'wave'} in it. ` +
        'The ghost on the left replays the clip.',
    );
  } catch (e) {
    status((e as Error).message, true);
  } finally {
    panel.setProgress(null);
  }
}

export async function loadCharacterFile(demo: DemoState, file: File): Promise<void> {
  try {
    const model = await parseCharacter(await file.arrayBuffer(), file.name, demo.stage.renderer);
    replaceCharacter(demo, 0, model, file.name);
    status(`Loaded ${file.name}.`);
  } catch (e) {
    status((e as Error).message, true);
  }
}

export async function loadIdleFile(demo: DemoState, file: File): Promise<void> {
  try {
    status(`Reading the idle ${file.name}…`, false, true);
    useIdle(demo, await idleFromFile(rig, new Uint8Array(await file.arrayBuffer()), file.name));
    status(`Idling with ${file.name}.`);
  } catch (e) {
    status((e as Error).message, true);
  }
}
