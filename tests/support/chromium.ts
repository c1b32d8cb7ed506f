/**
 * Debian's Chromium under playwright-core, and the built demo (dist/web) served by Vite's
 * preview server, for the browser tests. No test tool downloads a browser.
 */
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { chromium, type Browser } from 'playwright-core';
import { preview, type PreviewServer } from 'vite';
import { CHROMIUM, CHROMIUM_ARGS } from '../../src/bench/browserPage.ts';
import { repoRoot } from './helpers.ts';

export { CHROMIUM };

/** Why Chromium cannot be launched here, or null when it can. */
export function chromiumMissing(): string | null {
  return existsSync(CHROMIUM) ? null : `needs Chromium at ${CHROMIUM} (or CHROMIUM_PATH)`;
}

/** Why the demo's browser tests cannot run here, or null when they can. */
export function browserMissing(): string | null {
  const built = existsSync(join(repoRoot, 'dist/web/index.html'));
  return chromiumMissing() ?? (built ? null : 'needs the demo build in dist/web (npx vite build)');
}

/** Headless, software WebGL, nothing fetched beyond the page. */
export function launchChromium(): Promise<Browser> {
  return chromium.launch({
    executablePath: CHROMIUM,
    args: CHROMIUM_ARGS,
  });
}

/** dist/web on a free localhost port; its URL is `server.resolvedUrls!.local[0]`. */
export function previewDemo(): Promise<PreviewServer> {
  return preview({
    root: join(repoRoot, 'web'),
    configFile: join(repoRoot, 'vite.config.ts'),
    preview: { port: 0, host: '127.0.0.1' },
    logLevel: 'error',
  });
}

export function closePreview(server: PreviewServer | undefined): Promise<void> {
  return new Promise((resolve) => (server ? server.httpServer.close(() => resolve()) : resolve()));
}
