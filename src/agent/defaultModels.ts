/**
 * The default agent, shipped inside the package (public/models: agent.json and step.onnx),
 * found from this module's own URL, so it loads wherever the package is installed. Each file is
 * a literal `new URL(..., import.meta.url)`: an application's bundler (Vite) copies both into
 * its build; the package's own build leaves them alone (`@vite-ignore`) rather than inline them.
 */
import { fetchModelFile } from './fetchModelFile.ts';
import { ManifestError } from './manifestError.ts';
import type { ModelReader } from './sessions.ts';

function defaultFiles(): Record<string, URL> {
  // src/agent/ and dist/lib/ are both two folders below the package's root.
  return {
    'agent.json': new URL(/* @vite-ignore */ '../../public/models/agent.json', import.meta.url),
    'step.onnx': new URL(/* @vite-ignore */ '../../public/models/step.onnx', import.meta.url),
  };
}

/** A file: URL's bytes, through Node's fs (looked up at run time, so browsers never see it). */
async function readFileUrl(url: URL): Promise<Uint8Array> {
  const fs = globalThis.process?.getBuiltinModule?.('fs');
  if (!fs) throw new ManifestError(`cannot read ${url.href}: no file system here`);
  try {
    return new Uint8Array(await fs.promises.readFile(url));
  } catch (e) {
    throw new ManifestError(
      `cannot read ${url.pathname} (${(e as NodeJS.ErrnoException).code ?? e})`,
    );
  }
}

/** What an application does where the files are not served beside the package's module. */
export const DEFAULT_MODELS_FIX =
  "the package's default agent is fetched beside its own module: with Vite's dev server, add " +
  "optimizeDeps: { exclude: ['rlanimate', 'onnxruntime-web'] } to vite.config (a pre-bundled copy " +
  "looks for it under node_modules/); with another bundler, serve the package's public/models/ " +
  '(agent.json, step.onnx) at that URL, or load them with urlReader from where they are served';

/**
 * Reads the default agent's agent.json and step.onnx from the package: with `fetch` (or
 * `fetchFn`) in the browser, from the file system in Node. It has no three per-model files, so
 * it loads the fused step model only (not `fused: false`).
 */
export function defaultModels(fetchFn: typeof fetch = fetch): ModelReader {
  const files = defaultFiles();
  return (file) => {
    const url = files[file];
    if (!url)
      return Promise.reject(
        new ManifestError(
          `the default agent ships agent.json and step.onnx, not ${file} (for the three model files, load a folder that has them)`,
        ),
      );
    return url.protocol === 'file:'
      ? readFileUrl(url)
      : fetchModelFile(url, fetchFn, DEFAULT_MODELS_FIX);
  };
}
