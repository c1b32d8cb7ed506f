/**
 * The demo's controls: a click on the stage points at what it hits (a drag orbits the camera, or
 * moves the marker: markerDrag.ts), the wave, replay and add-character buttons, the sliders'
 * readouts, and the file inputs and drop zones for a clip's style, an idle or a character.
 */
import { Raycaster, Vector2 } from 'three';
import { addCharacter } from './demoCharacters.ts';
import { duration, exaggeration, pointAt, startReplay, wave } from './demoGestures.ts';
import { $, MAX_CHARACTERS, type DemoState } from './demoState.ts';
import { importClipStyle, loadCharacterFile, loadIdleFile } from './fileLoading.ts';
import { wireMarkerDrag } from './markerDrag.ts';
import { status } from './panel.ts';

export function wireUi(demo: DemoState): void {
  const { stage } = demo;
  const raycaster = new Raycaster();
  const ndc = new Vector2();
  let down: [number, number] | null = null;
  const canvas = stage.renderer.domElement;
  wireMarkerDrag(demo); // first: a press on the marker drags it, not the camera
  canvas.addEventListener('pointerdown', (e) => (down = [e.clientX, e.clientY]));
  canvas.addEventListener('pointerup', (e) => {
    // A drag orbits the camera; only a click places a target.
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 5) return;
    const r = canvas.getBoundingClientRect();
    ndc.set(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(ndc, stage.camera);
    const hit = raycaster.intersectObjects(stage.pickable, false)[0];
    if (hit) pointAt(demo, hit.point.x, hit.point.y, hit.point.z);
  });
  $('wave-left').addEventListener('click', () => wave(demo, 'left'));
  $('wave-right').addEventListener('click', () => wave(demo, 'right'));
  $('replay').addEventListener('click', () => void startReplay(demo));
  $('add-character').addEventListener('click', () => {
    if (demo.characters.length >= MAX_CHARACTERS)
      return status(`At most ${MAX_CHARACTERS} characters.`, true);
    if (!demo.idle) return status('The characters appear once agent.json is read.', true);
    addCharacter(demo);
  });
  const show = (id: string, text: () => string) =>
    $(id).addEventListener('input', () => ($(`${id}-value`).textContent = text()));
  show('exaggeration', () => exaggeration().toFixed(2));
  show('duration', () => `${duration().toFixed(2)}×`);
  const handlers: Record<string, (f: File) => Promise<void>> = {
    motion: (f) => importClipStyle(demo, f),
    idle: (f) => loadIdleFile(demo, f),
    character: (f) => loadCharacterFile(demo, f),
  };
  const onFile = (id: string, kind: string) =>
    $(id).addEventListener('change', (e) => {
      const input = e.target as HTMLInputElement;
      const f = input.files?.[0];
      // Cleared once read, so choosing the same file again reads it again.
      if (f) void handlers[kind](f).finally(() => (input.value = ''));
    });
  onFile('motion-file', 'motion');
  onFile('idle-file', 'idle');
  onFile('character-file', 'character');
  const zoneOf = (e: DragEvent) => (e.target as Element | null)?.closest?.('[data-drop]');
  window.addEventListener('dragover', (e) => {
    e.preventDefault();
    document.querySelectorAll('.dragging').forEach((z) => z.classList.remove('dragging'));
    zoneOf(e)?.classList.add('dragging');
  });
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    const zone = zoneOf(e);
    zone?.classList.remove('dragging');
    const f = e.dataTransfer?.files[0];
    // Dropped on a labelled zone: what it says; anywhere else: a character.
    if (f) void handlers[zone?.getAttribute('data-drop') ?? 'character'](f);
  });
}

export function enableGestures(on: boolean): void {
  for (const id of ['wave-left', 'wave-right', 'replay'])
    ($(id) as HTMLButtonElement).disabled = !on;
}
