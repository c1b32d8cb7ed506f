/**
 * Dragging the marker: a press on the marker moves it in the plane facing the camera (instead
 * of orbiting the camera or pointing). A held point follows it as it moves; a point that does
 * not hold points again where it is let go. Unticking "Hold" releases the held points.
 */
import { Plane, Raycaster, Vector2, Vector3 } from 'three';
import { pointAt } from './demoGestures.ts';
import { $, type DemoState } from './demoState.ts';

export function wireMarkerDrag(demo: DemoState): void {
  const { stage } = demo;
  const canvas = stage.renderer.domElement;
  const raycaster = new Raycaster();
  const ndc = new Vector2();
  const plane = new Plane();
  const normal = new Vector3();
  const hit = new Vector3();
  const holding = () => ($('hold') as HTMLInputElement).checked;
  let dragging = false;
  const rayAt = (e: PointerEvent) => {
    const r = canvas.getBoundingClientRect();
    ndc.set(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(ndc, stage.camera);
  };
  // Capture listeners on the canvas run before the orbit controls' and the click handler's.
  canvas.addEventListener(
    'pointerdown',
    (e) => {
      if (!stage.marker.visible) return;
      rayAt(e);
      if (raycaster.intersectObject(stage.marker, false).length === 0) return;
      dragging = true;
      plane.setFromNormalAndCoplanarPoint(
        stage.camera.getWorldDirection(normal),
        stage.marker.position,
      );
      canvas.setPointerCapture(e.pointerId);
      e.stopImmediatePropagation();
    },
    { capture: true },
  );
  canvas.addEventListener(
    'pointermove',
    (e) => {
      if (!dragging) return;
      rayAt(e);
      if (raycaster.ray.intersectPlane(plane, hit)) stage.marker.position.copy(hit);
      e.stopImmediatePropagation();
    },
    { capture: true },
  );
  canvas.addEventListener(
    'pointerup',
    (e) => {
      if (!dragging) return;
      dragging = false;
      e.stopImmediatePropagation();
      const p = stage.marker.position;
      const held = demo.pool?.agents.some((a) => (a.active?.hold ?? 0) > (a.active?.held ?? 0));
      if (!(holding() && held)) pointAt(demo, p.x, p.y, p.z);
    },
    { capture: true },
  );
  $('hold').addEventListener('change', () => {
    if (!holding()) for (const agent of demo.pool?.agents ?? []) agent.release();
  });
}
