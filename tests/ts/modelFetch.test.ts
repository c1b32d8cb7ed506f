/**
 * An agent's files fetched over HTTP, where what comes back is not the file: a dev server's HTML
 * page (Vite's answer for a path it does not serve, such as the package's models under a
 * pre-bundled copy) or an error status. The load rejects naming the URL fetched, what came back
 * and the fix, rather than failing later on JSON that does not parse.
 */
import { describe, expect, it } from 'vitest';
import { DEFAULT_MODELS_FIX } from '../../src/agent/defaultModels.ts';
import { fetchModelFile, isHtmlPage } from '../../src/agent/fetchModelFile.ts';
import { ManifestError } from '../../src/agent/manifest.ts';
import { AgentPool } from '../../src/agent/pool.ts';
import { readManifest, urlReader } from '../../src/agent/sessions.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';

/** Where Vite 7's dev server, without the optimizeDeps exclude, sends the default agent's fetch. */
const PREBUNDLED = 'http://localhost:5173/node_modules/public/models/';
const INDEX_HTML = '<!doctype html>\n<html><head><script type="module" src="/main.ts"></script>';

/** A fetch that answers every URL with `response()`, and lists the URLs asked for. */
function answering(response: () => Response) {
  const asked: string[] = [];
  const fetchFn = (async (url: URL | string) => {
    asked.push(String(url));
    return response();
  }) as typeof fetch;
  return { asked, fetchFn };
}

const htmlPage = () =>
  new Response(INDEX_HTML, { status: 200, headers: { 'content-type': 'text/html' } });

describe('fetching an agent', () => {
  it('refuses an HTML page for agent.json, naming the URL, the page and where to serve the folder', async () => {
    const { asked, fetchFn } = answering(htmlPage);
    const load = AgentPool.load(urlReader(PREBUNDLED, fetchFn), rig);
    await expect(load).rejects.toBeInstanceOf(ManifestError);
    await expect(load).rejects.toThrow(
      `cannot load ${PREBUNDLED}agent.json: an HTML page came back, not the file`,
    );
    await expect(load).rejects.toThrow(`serve the agent's folder (agent.json`);
    await expect(load).rejects.toThrow(`at ${PREBUNDLED}`);
    await expect(load).rejects.not.toThrow(/not valid JSON/);
    expect(asked).toEqual([`${PREBUNDLED}agent.json`]);
  });

  it('refuses a 404, naming the URL and the status', async () => {
    const { fetchFn } = answering(
      () => new Response('Not found', { status: 404, statusText: 'Not Found' }),
    );
    await expect(readManifest(urlReader('/models', fetchFn), rig)).rejects.toThrow(
      /^cannot load file:\/\/\/models\/agent\.json: HTTP 404 Not Found came back; serve the agent's folder/,
    );
  });

  it('names a fetch that fails outright, with the URL', async () => {
    const fetchFn = (async () => {
      throw new TypeError('Failed to fetch');
    }) as typeof fetch;
    await expect(readManifest(urlReader(PREBUNDLED, fetchFn), rig)).rejects.toThrow(
      `cannot fetch ${PREBUNDLED}agent.json (Failed to fetch); serve`,
    );
  });

  it("the default agent's fix is Vite's optimizeDeps exclude, or serving public/models/", async () => {
    const { fetchFn } = answering(htmlPage);
    const url = new URL(`${PREBUNDLED}step.onnx`);
    const fetched = fetchModelFile(url, fetchFn, DEFAULT_MODELS_FIX);
    await expect(fetched).rejects.toThrow(`cannot load ${url.href}: an HTML page came back`);
    await expect(fetched).rejects.toThrow(
      "optimizeDeps: { exclude: ['rlanimate', 'onnxruntime-web'] }",
    );
    await expect(fetched).rejects.toThrow("serve the package's public/models/");
  });

  it('tells a page from a model file by its content type or its first character', () => {
    const bytes = (s: string) => new TextEncoder().encode(s);
    expect(isHtmlPage(bytes('{"formatVersion": 1}'), 'application/json')).toBe(false);
    expect(isHtmlPage(Uint8Array.of(0x08, 0x07, 0x12), 'application/octet-stream')).toBe(false);
    expect(isHtmlPage(bytes('{"a": 1}'), 'text/html; charset=utf-8')).toBe(true);
    expect(isHtmlPage(bytes('\n  <!DOCTYPE html>'), null)).toBe(true);
  });

  it('a reader of its own that hands back a page gets agent.json named as an HTML page', async () => {
    const read = async () => new TextEncoder().encode(INDEX_HTML);
    await expect(readManifest(read, rig)).rejects.toThrow(/^agent\.json is an HTML page, not JSON/);
  });
});
