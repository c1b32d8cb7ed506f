import { fileURLToPath } from 'node:url';

/**
 * The package's own agent folder (public/models beside src/), so that `generate` and `bench`
 * find it from any working directory. Installed, it holds agent.json and step.onnx; in the
 * repository, the three per-model files as well.
 */
export const DEFAULT_MODELS_DIR = fileURLToPath(
  new URL(/* @vite-ignore */ '../../public/models', import.meta.url),
);
