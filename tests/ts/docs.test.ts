/**
 * docs/embedding.md against the package's types, read by the TypeScript compiler: the page names
 * every export of src/index.ts ('rlanimate'), src/tools.ts ('rlanimate/tools'), src/node.ts
 * ('rlanimate/node') and src/worker.ts ('rlanimate/worker'), its reference lists each under its
 * entry, every call it shows (`name(` or `x.name(`) is of an export or a member of one, and its
 * complete example, and the README's embedding snippet, type-check against the sources as an
 * embedder's files importing 'rlanimate'.
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import ts from 'typescript';
import { beforeAll, describe, expect, it } from 'vitest';
import { repoRoot } from '../support/helpers.ts';

const DOC = 'docs/embedding.md';
const ENTRIES = {
  rlanimate: 'src/index.ts',
  'rlanimate/tools': 'src/tools.ts',
  'rlanimate/node': 'src/node.ts',
  'rlanimate/worker': 'src/worker.ts',
};
/** Where the examples are compiled from, as if they were files of the repository (never written). */
const EXAMPLE_PATH = join(repoRoot, 'tests/ts/embedding-example.ts');
const README_PATH = join(repoRoot, 'tests/ts/readme-example.ts');
/** What the README's snippet takes as the page's own: its character, renderer, scene and camera. */
const README_PAGE = `import type { Camera, Object3D, Scene, WebGLRenderer } from 'three';
declare const character: Object3D, renderer: WebGLRenderer, scene: Scene, camera: Camera;
`;

/** The README's embedding snippet: the ```ts block of its "## Embedding" section. */
function readmeSnippet(markdown: string): string | null {
  const section = markdown.slice(markdown.indexOf('\n## Embedding\n'));
  return /^```ts\n([\s\S]*?)^```/m.exec(section)?.[1] ?? null;
}

/**
 * The page's code: its fenced blocks (the one tagged `ts example` apart, and those tagged
 * `ts three`, which show three.js's own API: its loaders' decoders) and inline spans.
 */
function codeOf(markdown: string): { example: string | null; other: string[] } {
  let example: string | null = null;
  const other: string[] = [];
  const prose = markdown.replace(/^```([^\n]*)\n([\s\S]*?)^```\s*$/gm, (_, info, body) => {
    const tag = String(info).trim();
    if (tag === 'ts example' && example === null) example = body;
    else if (tag !== 'ts three') other.push(body);
    return '';
  });
  for (const m of prose.matchAll(/`([^`]+)`/g)) other.push(m[1]);
  return { example, other };
}

/** Whether `code` names `name` as a whole identifier. */
function names(code: string, name: string): boolean {
  return new RegExp(`(^|[^\\w$])${name.replace(/\$/g, '\\$')}($|[^\\w$])`).test(code);
}

/** The reference's section for each entry: its text from "### `entry`" to the next heading. */
function referenceSections(markdown: string): Map<string, string> {
  const reference = markdown.slice(markdown.indexOf('\n## Reference'));
  const sections = new Map<string, string>();
  for (const m of reference.matchAll(/^### `([^`]+)`[^\n]*\n([\s\S]*?)(?=^#{2,3} |(?![\s\S]))/gm))
    sections.set(m[1], m[2]);
  return sections;
}

/**
 * Identifiers called in `code`: `name(`, `new Name(` and `x.name(`, less the calls of the
 * platform's own globals (`performance.now()`), which are not the package's.
 */
function calledNames(code: string): string[] {
  return [
    ...code.matchAll(
      /(?<![\w$]|\b(?:performance|Math|JSON|console|document)\.)([A-Za-z_$][\w$]*)\s*\(/g,
    ),
  ].map((m) => m[1]);
}

interface Api {
  exports: Map<string, string>;
  members: Set<string>;
  exampleProblems: string[];
}

/**
 * The exports of the entries, the members of every exported class, interface and namespace, and
 * the problems the compiler finds in each of `examples` (file path to code).
 */
function readApi(examples: ReadonlyMap<string, string>): Api {
  const cfg = ts.getParsedCommandLineOfConfigFile(
    join(repoRoot, 'tsconfig.json'),
    {},
    { ...ts.sys, onUnRecoverableConfigFileDiagnostic: () => {} },
  )!;
  const options: ts.CompilerOptions = {
    ...cfg.options,
    paths: Object.fromEntries(
      Object.entries(ENTRIES).map(([name, file]) => [name, [join(repoRoot, file)]]),
    ),
  };
  const host = ts.createCompilerHost(options);
  const { getSourceFile, fileExists, readFile } = host;
  host.getSourceFile = (name, language, ...rest) =>
    examples.has(name)
      ? ts.createSourceFile(name, examples.get(name)!, language)
      : getSourceFile.call(host, name, language, ...rest);
  host.fileExists = (name) => examples.has(name) || fileExists.call(host, name);
  host.readFile = (name) => examples.get(name) ?? readFile.call(host, name);
  const roots = Object.values(ENTRIES).map((f) => join(repoRoot, f));
  const program = ts.createProgram([...roots, ...examples.keys()], options, host);
  const checker = program.getTypeChecker();

  const exports = new Map<string, string>();
  const members = new Set<string>();
  for (const [entry, file] of Object.entries(ENTRIES)) {
    const module = checker.getSymbolAtLocation(program.getSourceFile(join(repoRoot, file))!)!;
    for (const e of checker.getExportsOfModule(module)) {
      exports.set(e.name, entry);
      const s = e.flags & ts.SymbolFlags.Alias ? checker.getAliasedSymbol(e) : e;
      const types: ts.Type[] = [];
      if (s.flags & (ts.SymbolFlags.Class | ts.SymbolFlags.Interface | ts.SymbolFlags.TypeAlias))
        types.push(checker.getDeclaredTypeOfSymbol(s));
      if (s.flags & ts.SymbolFlags.Class && s.valueDeclaration)
        types.push(checker.getTypeOfSymbolAtLocation(s, s.valueDeclaration)); // statics
      for (const t of types) for (const p of checker.getPropertiesOfType(t)) members.add(p.name);
      if (s.flags & ts.SymbolFlags.ValueModule)
        for (const p of checker.getExportsOfModule(s)) members.add(p.name);
    }
  }

  const exampleProblems = [...examples.keys()].flatMap((path) => {
    const sf = program.getSourceFile(path)!;
    const file = path.split('/').pop();
    return [...program.getSyntacticDiagnostics(sf), ...program.getSemanticDiagnostics(sf)].map(
      (d) => {
        const at = d.start === undefined ? '?' : sf.getLineAndCharacterOfPosition(d.start).line + 1;
        return `${file} line ${at}: ${ts.flattenDiagnosticMessageText(d.messageText, '\n')}`;
      },
    );
  });
  return { exports, members, exampleProblems };
}

describe(DOC, () => {
  const text = readFileSync(join(repoRoot, DOC), 'utf8');
  const { example, other } = codeOf(text);
  const readme = readmeSnippet(readFileSync(join(repoRoot, 'README.md'), 'utf8'));
  let api: Api;
  beforeAll(() => {
    api = readApi(
      new Map([
        [EXAMPLE_PATH, example ?? ''],
        [README_PATH, README_PAGE + (readme ?? '')],
      ]),
    );
  }, 120_000);

  it('has a complete example: the default agent, a Mixamo character, click-to-point', () => {
    expect(example, 'a ```ts example block').not.toBeNull();
    expect(example).toMatch(/from 'rlanimate'/);
    expect(example).toMatch(/AgentPool\.load\(defaultModels\(\)/);
    for (const file of ['agent.json', 'step.onnx'])
      // what defaultModels() reads
      expect(existsSync(join(repoRoot, 'public/models', file)), file).toBe(true);
    expect(example).toMatch(/new MixamoBinding\(/);
    expect(example).toMatch(/addEventListener\('click'/);
    expect(example).toMatch(/\.point\(/);
    expect(example).toMatch(/renderer\.render\(scene, camera\)/);
  });

  it("type-checks its example and the README's snippet against the sources", () => {
    expect(readme, "README.md's Embedding section has a ```ts block").not.toBeNull();
    // The README shows what the guide's page does: the point finished on the character's finger.
    expect(readme).toMatch(/binding\.show\(agent\)/);
    expect(api.exampleProblems).toEqual([]);
  });

  it('names every export of rlanimate, rlanimate/tools and rlanimate/node', () => {
    expect(api.exports.size).toBeGreaterThan(20);
    const code = other.join('\n');
    const unnamed = [...api.exports]
      .filter(([name]) => !names(code, name))
      .map(([name, entry]) => `${name} (${entry})`);
    expect(unnamed).toEqual([]);
  });

  it("lists each export in the reference under its own entry's heading", () => {
    const sections = referenceSections(text);
    expect([...sections.keys()]).toEqual(Object.keys(ENTRIES));
    const misplaced = [...api.exports]
      .filter(([name, entry]) => !names(sections.get(entry) ?? '', name))
      .map(([name, entry]) => `${name} (${entry})`);
    expect(misplaced).toEqual([]);
  });

  it('shows only calls of exports and of their members', () => {
    const known = (name: string) => api.exports.has(name) || api.members.has(name);
    const unknown = [...new Set(other.flatMap(calledNames))].filter((n) => !known(n));
    expect(unknown).toEqual([]);
  });
});
