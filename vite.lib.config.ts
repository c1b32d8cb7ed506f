/**
 * The npm package build (Vite library mode): typed ES modules in dist/lib, with three and
 * onnxruntime-web left to the application (peer dependencies), and the command line (cli.js,
 * which bin/rlanimate.mjs runs) sharing their chunks. No source maps: the package ships no
 * sources for them to show. Types: tsconfig.lib.json.
 * Run: npm run build:lib (both builds: the library, then its worker)
 */
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { defineConfig, type Plugin } from 'vite';

/**
 * The default agent's `new URL(..., import.meta.url)`s (src/agent/defaultModels.ts) carry
 * `@vite-ignore`, so this build leaves them as they are instead of inlining the models; the
 * marker is blanked out of the output, so the application's bundler does copy the files.
 */
const unmarkModelUrls: Plugin = {
  name: 'rlanimate:unmark-model-urls',
  renderChunk(code) {
    const marker = /\/\*\s*@vite-ignore\s*\*\//g;
    return marker.test(code)
      ? { code: code.replace(marker, (m) => ' '.repeat(m.length)), map: null }
      : null;
  },
};

/**
 * The models' worker (agent/inferenceWorker.ts) ships as its own module, dist/lib/worker.js
 * (built by `--mode worker`), importing onnxruntime-web like the rest: left alone, library mode
 * would bundle it with onnxruntime and its wasm inlined. The URL that `rlanimate/worker`
 * (src/worker.ts) starts it from is hidden from this build behind a placeholder and written back
 * as `new Worker(new URL('./worker.js', import.meta.url))`, the pattern an application's bundler
 * (Vite) bundles a worker from.
 */
const WORKER_URL = /new URL\('\.\/agent\/inferenceWorker\.ts', import\.meta\.url\)/;
const shipWorker: Plugin = {
  name: 'rlanimate:ship-worker',
  enforce: 'pre',
  transform(code, id) {
    if (!id.endsWith('/src/worker.ts')) return null;
    if (!WORKER_URL.test(code))
      this.error("src/worker.ts no longer names './agent/inferenceWorker.ts'");
    return { code: code.replace(WORKER_URL, '__RLANIMATE_WORKER_URL__'), map: null };
  },
  renderChunk(code) {
    return code.includes('__RLANIMATE_WORKER_URL__')
      ? {
          code: code.replace('__RLANIMATE_WORKER_URL__', 'new URL("./worker.js", import.meta.url)'),
          map: null,
        }
      : null;
  },
};

/**
 * The licences of the packages a build bundles (fflate's inflate, for the FBX check), which their
 * terms ask to travel with the code: one text file beside the modules, `file`.
 */
function bundledLicences(file: string): Plugin {
  return {
    name: 'rlanimate:bundled-licences',
    generateBundle() {
      const roots = new Set<string>();
      for (const id of this.getModuleIds()) {
        const m = /^(.*[/\\]node_modules[/\\](?:@[^/\\]+[/\\])?[^/\\]+)[/\\]/.exec(id);
        if (m) roots.add(m[1]);
      }
      if (roots.size === 0) return;
      const texts = [...roots].sort().map((root) => {
        const pkg = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
        const licence = readdirSync(root).find((f) => /^licen[cs]e/i.test(f));
        if (!licence) this.error(`${pkg.name} is bundled and has no licence file to ship`);
        const text = readFileSync(join(root, licence), 'utf8').trim();
        return `${pkg.name} ${pkg.version} (${pkg.license})\n\n${text}\n`;
      });
      this.emitFile({ type: 'asset', fileName: file, source: texts.join('\n---\n\n') });
    },
  };
}

const ENTRIES: Record<string, string> = {
  rlanimate: 'src/index.ts',
  tools: 'src/tools.ts',
  node: 'src/node.ts',
  /** `rlanimate/worker`, the entry that makes `worker: true` start worker.js in a browser. */
  modelsWorker: 'src/worker.ts',
  cli: 'src/cli/main.ts',
};
const WORKER_ENTRY: Record<string, string> = { worker: 'src/agent/inferenceWorker.ts' };

export default defineConfig(({ mode }) => ({
  publicDir: false,
  plugins: [
    unmarkModelUrls,
    shipWorker,
    bundledLicences(
      mode === 'worker' ? 'THIRD-PARTY-LICENSES.worker.txt' : 'THIRD-PARTY-LICENSES.txt',
    ),
  ],
  build: {
    outDir: 'dist/lib',
    emptyOutDir: false, // the types are written beside it
    sourcemap: false,
    target: 'es2022',
    lib: {
      entry: mode === 'worker' ? WORKER_ENTRY : ENTRIES,
      formats: ['es'],
    },
    rollupOptions: { external: [/^three($|\/)/, /^onnxruntime-web($|\/)/, /^node:/] },
  },
}));
