/**
 * The browser side of `rlanimate bench --browser`: Debian's Chromium (never a downloaded one)
 * under playwright-core, the repository's demo build (dist/web) on a local Vite preview server,
 * served cross-origin isolated so that performance.now() resolves microseconds, and what a page
 * transfers, read from Chromium's network layer. playwright-core and Vite are the repository's
 * development tools, imported only here, so an installed package's plain `bench` needs neither.
 */
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';
import type { Browser, Page } from 'playwright-core';
import type { PreviewServer } from 'vite';

export const CHROMIUM = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
/** Headless, software WebGL, nothing fetched beyond the page. */
export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
];
/** The headers that make a page cross-origin isolated (microsecond performance.now()). */
export const CROSS_ORIGIN_ISOLATED = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};
/** The package's root: src/bench/ is two folders below it. */
const root = fileURLToPath(new URL(/* @vite-ignore */ '../../', import.meta.url));

/** Why the browser benchmark cannot run here, or null when it can. */
export function browserBenchMissing(): string | null {
  if (!existsSync(CHROMIUM))
    return `bench --browser needs Chromium at ${CHROMIUM} (set CHROMIUM_PATH to another)`;
  if (!existsSync(join(root, 'web/bench/index.html')))
    return 'bench --browser measures the demo build, which only the repository has (web/)';
  if (!existsSync(join(root, 'dist/web/bench/index.html')))
    return 'bench --browser needs the demo build in dist/web: run `npx vite build` first';
  return null;
}

export interface BrowserSession {
  browser: Browser;
  server: PreviewServer;
  url: string;
  close(): Promise<void>;
}

async function devModule<T>(name: string): Promise<T> {
  try {
    return (await import(name)) as T;
  } catch {
    throw new Error(
      `bench --browser needs ${name} (a development dependency): npm install ${name}`,
    );
  }
}

export async function openBrowser(): Promise<BrowserSession> {
  const { chromium } = await devModule<typeof import('playwright-core')>('playwright-core');
  const { preview } = await devModule<typeof import('vite')>('vite');
  const server = await preview({
    root: join(root, 'web'),
    configFile: join(root, 'vite.config.ts'),
    preview: {
      port: 0,
      host: '127.0.0.1',
      headers: CROSS_ORIGIN_ISOLATED,
    },
    logLevel: 'error',
  });
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: CHROMIUM_ARGS,
  });
  return {
    browser,
    server,
    url: server.resolvedUrls!.local[0],
    close: async () => {
      await browser.close();
      await new Promise<void>((resolve) => server.httpServer.close(() => resolve()));
    },
  };
}

export interface Transferred {
  responses: number;
  raw: number;
  gzipped: number;
}

/** Starts recording `page`'s responses; the returned function sums those finished so far. */
export async function recordTransfers(page: Page): Promise<() => Promise<Transferred>> {
  const bodies: Promise<Buffer | null>[] = [];
  const http = new Set<string>();
  const cdp = await page.context().newCDPSession(page);
  cdp.on('Network.responseReceived', (e) => {
    if (e.response.url.startsWith('http')) http.add(e.requestId);
  });
  cdp.on('Network.loadingFinished', (e) => {
    if (!http.has(e.requestId)) return;
    bodies.push(
      cdp.send('Network.getResponseBody', { requestId: e.requestId }).then(
        (r) => Buffer.from(r.body, r.base64Encoded ? 'base64' : 'utf8'),
        () => null, // a response with no body (a redirect, a 304)
      ),
    );
  });
  // Room for every body the page loads (Chromium evicts beyond it).
  await cdp.send('Network.enable', { maxTotalBufferSize: 200e6, maxResourceBufferSize: 200e6 });
  return async () => {
    const got = (await Promise.all([...bodies])).filter((b): b is Buffer => b !== null);
    return {
      responses: got.length,
      raw: got.reduce((s, b) => s + b.length, 0),
      gzipped: got.reduce((s, b) => s + gzipSync(b).length, 0),
    };
  };
}
