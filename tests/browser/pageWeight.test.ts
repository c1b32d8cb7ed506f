/**
 * What the built demo costs a visitor: every response Chromium receives from navigation until
 * the agent is ready, read from its network layer (the DevTools protocol): the bodies as served
 * (raw) and gzipped, which is what a host that compresses every response sends. Vite's preview
 * server gzips scripts but not the .wasm, so what crossed its wire is printed beside them.
 */
import { gzipSync } from 'node:zlib';
import type { Browser, Page } from 'playwright-core';
import type { PreviewServer } from 'vite';
import { afterAll, describe, expect } from 'vitest';
import { browserMissing, closePreview, launchChromium, previewDemo } from '../support/chromium.ts';
import { itNeeding } from '../support/skips.ts';

const missingBrowser = browserMissing();
/** The page's budget until ready, gzipped. */
const MAX_GZIPPED = 5e6;
/** Room in the protocol's buffers for every body the page loads (Chromium evicts beyond it). */
const BUFFER_BYTES = 200e6;

interface Transfer {
  file: string;
  raw: number;
  gzipped: number;
  /** Headers and body as they crossed the preview server's wire. */
  wire: number;
}

/** The page's responses, each measured once it has finished loading. */
async function recordTransfers(page: Page): Promise<Promise<Transfer | null>[]> {
  const transfers: Promise<Transfer | null>[] = [];
  const files = new Map<string, string>();
  const cdp = await page.context().newCDPSession(page);
  cdp.on('Network.responseReceived', (e) => {
    const url = new URL(e.response.url);
    if (url.protocol.startsWith('http')) files.set(e.requestId, url.pathname);
  });
  cdp.on('Network.loadingFinished', (e) => {
    const file = files.get(e.requestId);
    if (file === undefined) return;
    transfers.push(
      cdp.send('Network.getResponseBody', { requestId: e.requestId }).then(
        (r) => {
          const body = Buffer.from(r.body, r.base64Encoded ? 'base64' : 'utf8');
          return {
            file,
            raw: body.length,
            gzipped: gzipSync(body).length,
            wire: e.encodedDataLength,
          };
        },
        () => null, // a response with no body (a redirect, a 304)
      ),
    );
  });
  await cdp.send('Network.enable', {
    maxTotalBufferSize: BUFFER_BYTES,
    maxResourceBufferSize: BUFFER_BYTES,
  });
  return transfers;
}

const mb = (bytes: number) => `${(bytes / 1e6).toFixed(2)} MB`;

describe('the demo page', () => {
  let server: PreviewServer | undefined;
  let browser: Browser | undefined;
  afterAll(async () => {
    await browser?.close();
    await closePreview(server);
  });

  itNeeding(
    missingBrowser && `the page's weight is measured in Chromium: ${missingBrowser}`,
    'loads until ready in at most 5 MB gzipped: the plain wasm runtime and step.onnx alone',
    async () => {
      server = await previewDemo();
      browser = await launchChromium();
      const page = await browser.newPage({ viewport: { width: 1100, height: 700 } });
      const transfers = await recordTransfers(page);
      await page.goto(server.resolvedUrls!.local[0]);
      await page.waitForFunction(() => (window as any).rlanimateDemo?.phase !== 'loading', null, {
        timeout: 90_000,
      });
      expect(await page.evaluate(() => (window as any).rlanimateDemo.phase)).toBe('ready');
      const files = (await Promise.all([...transfers])).filter((t): t is Transfer => t !== null);
      const raw = files.reduce((s, t) => s + t.raw, 0);
      const gzipped = files.reduce((s, t) => s + t.gzipped, 0);
      const wire = files.reduce((s, t) => s + t.wire, 0);
      for (const t of [...files].sort((a, b) => b.raw - a.raw))
        console.log(`${mb(t.raw).padStart(9)} raw ${mb(t.gzipped).padStart(9)} gzipped  ${t.file}`);
      console.log(
        `the demo until ready: ${files.length} responses, ${mb(raw)} raw, ${mb(gzipped)} gzipped (${mb(wire)} over the preview server's wire)`,
      );
      const named = (pattern: RegExp) =>
        files.map((t) => t.file.split('/').pop()!).filter((f) => pattern.test(f));
      expect(named(/\.onnx$/)).toEqual(['step.onnx']);
      const wasm = named(/\.wasm$/);
      expect(wasm).toHaveLength(1);
      expect(wasm[0]).toMatch(/^ort-wasm-simd-threaded-[\w-]+\.wasm$/); // not the .jsep (WebGPU) build
      expect(gzipped).toBeLessThanOrEqual(MAX_GZIPPED);
    },
    120_000,
  );
});
