/**
 * One file of an agent fetched over HTTP. What comes back may not be the file: an error status,
 * or an HTML page, which a dev server sends for a path it does not serve (Vite's index.html
 * fallback). Either is refused with a ManifestError naming the URL fetched, what came back and
 * `fix`, what the reader's user does about it; a body that is a page would otherwise surface
 * later as JSON that does not parse or a model that does not open.
 */
import { ManifestError } from './manifestError.ts';

/** Whether `bytes` (with the response's content type) is an HTML page rather than a model file. */
export function isHtmlPage(bytes: Uint8Array, contentType: string | null): boolean {
  if (contentType && /\btext\/html\b/i.test(contentType)) return true;
  // Neither agent.json ('{') nor an ONNX protobuf starts with '<' after white space.
  let k = 0;
  while (
    k < bytes.length &&
    k < 64 &&
    (bytes[k] === 0x20 || (bytes[k] >= 0x09 && bytes[k] <= 0x0d))
  )
    k++;
  return bytes[k] === 0x3c; // '<'
}

export async function fetchModelFile(
  url: URL,
  fetchFn: typeof fetch,
  fix: string,
): Promise<Uint8Array> {
  let res: Response;
  try {
    res = await fetchFn(url);
  } catch (e) {
    throw new ManifestError(`cannot fetch ${url.href} (${(e as Error).message}); ${fix}`);
  }
  if (!res.ok) {
    const status = `HTTP ${res.status}${res.statusText ? ` ${res.statusText}` : ''}`;
    throw new ManifestError(`cannot load ${url.href}: ${status} came back; ${fix}`);
  }
  const bytes = new Uint8Array(await res.arrayBuffer());
  if (isHtmlPage(bytes, res.headers.get('content-type')))
    throw new ManifestError(
      `cannot load ${url.href}: an HTML page came back, not the file (the server does not serve it there); ${fix}`,
    );
  return bytes;
}
