/**
 * The npm package build (Vite library mode): typed ES modules in dist/lib, with three and
 * onnxruntime-web left to the application (peer dependencies). Types: tsconfig.lib.json.
 * Run: npm run build:lib
 */
import { defineConfig, type Plugin } from 'vite';

/**
 * The default agent's `new URL(..., import.meta.url)`s (src/agent/defaultModels.ts) carry
 * `@vite-ignore`, so this build leaves them as they are instead of inlining the models; the
 * marker is blanked out of the output (same length: the source map still fits), so the
 * application's bundler does copy the files.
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

export default defineConfig({
  publicDir: false,
  plugins: [unmarkModelUrls],
  build: {
    outDir: 'dist/lib',
    emptyOutDir: false, // the types are written beside it
    sourcemap: true,
    target: 'es2022',
    lib: {
      entry: { rlanimate: 'src/index.ts', node: 'src/node.ts' },
      formats: ['es'],
    },
    rollupOptions: { external: [/^three($|\/)/, /^onnxruntime-web($|\/)/, /^node:/] },
  },
});
