/**
 * The npm package build (Vite library mode): typed ES modules in dist/lib, with three and
 * onnxruntime-web left to the application (peer dependencies). Types: tsconfig.lib.json.
 * Run: npm run build:lib
 */
import { defineConfig } from 'vite';

export default defineConfig({
  publicDir: false,
  build: {
    outDir: 'dist/lib',
    emptyOutDir: false, // the types are written beside it
    sourcemap: true,
    target: 'es2022',
    lib: {
      entry: { rlanimate: 'src/index.ts', node: 'src/node.ts' },
      formats: ['es'],
    },
    rollupOptions: { external: [/^three($|\/)/, 'onnxruntime-web', /^node:/] },
  },
});
