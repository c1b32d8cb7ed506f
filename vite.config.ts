import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';

const page = (path: string) => fileURLToPath(new URL(path, import.meta.url));

// The demo lives in web/; the shipped models are served from public/models/.
export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  build: {
    outDir: '../dist/web',
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 2000,
    rollupOptions: {
      input: {
        main: page('web/index.html'),
        embed: page('web/embed/index.html'),
        bench: page('web/bench/index.html'),
      },
    },
  },
  // onnxruntime-web finds its .wasm next to its own module; pre-bundling would move it away.
  optimizeDeps: { exclude: ['onnxruntime-web'] },
  server: { port: 5173, strictPort: false },
  preview: { port: 4173, strictPort: false },
});
