/**
 * The worker's side of a pool loaded with `worker: true`: it loads the models through the page's
 * reader (each file asked for by message, so the same files are read and checked as in-thread),
 * then runs each step the page sends on a StepCore and sends back the rows' poses, their buffers
 * transferred. Messages are handled one after another, in the order they came.
 */
import { loadModels, type ModelReader } from './sessions.ts';
import { createOutput, buffersOf } from './stepBatch.ts';
import { StepCore } from './stepCore.ts';
import {
  errorData,
  errorFrom,
  rigFromData,
  type Endpoint,
  type FromWorker,
  type ToWorker,
} from './workerProtocol.ts';

export function serveInference(port: Endpoint): void {
  let core: StepCore | null = null;
  let poseSize = 0;
  const reads = new Map<number, { resolve: (b: Uint8Array) => void; reject: (e: Error) => void }>();
  let nextRead = 0;
  const send = (m: FromWorker, transfer: Transferable[] = []) => port.postMessage(m, transfer);
  const read: ModelReader = (file) =>
    new Promise((resolve, reject) => {
      const id = nextRead++;
      reads.set(id, { resolve, reject });
      send({ type: 'read', id, file });
    });
  const loaded = () => {
    if (!core) throw new Error('the models are not loaded');
    return core;
  };

  async function handle(m: ToWorker): Promise<void> {
    switch (m.type) {
      case 'load': {
        const rig = rigFromData(m.rig);
        const { size, fused } = m.options;
        const models = await loadModels(read, rig, { batch: size, fused: fused !== false });
        core = new StepCore(rig, models, m.options);
        poseSize = rig.joints.length * 4;
        return send({ type: 'loaded', fused: core.fused, movingJoints: core.movingJoints });
      }
      case 'step': {
        const out = createOutput(m.batch.count, poseSize);
        await loaded().run(m.batch, out);
        return send({ type: 'stepped', out }, buffersOf(out));
      }
      case 'reset':
        return loaded().reset(m.row, m.start);
      case 'infer':
        await loaded().inferOnly();
        return send({ type: 'inferred' });
    }
  }

  let queue = Promise.resolve();
  port.onmessage = (e: MessageEvent) => {
    const m = e.data as ToWorker;
    if (m.type === 'file') {
      // Answered at once, not queued: the load in progress awaits it.
      const pending = reads.get(m.id);
      reads.delete(m.id);
      if (m.error) pending?.reject(errorFrom(m.error));
      else pending?.resolve(m.bytes!);
      return;
    }
    queue = queue.then(() =>
      handle(m).catch((error: unknown) => send({ type: 'failed', error: errorData(error) })),
    );
  };
}
