// Import cycles in each DIR given (src when none), by madge: between files, and between the
// folders directly under each DIR (a file in src/data/procedural/ counts as src/data/). One madge
// pass reads every DIR, so a file that several of them reach (tests import src) is parsed once.
// Prints each cycle; exits 1 if there is one. Run: npm run cycles, or node scripts/cycles.mjs DIR...
import madge from 'madge';

const roots = (process.argv.length > 2 ? process.argv.slice(2) : ['src']).map((r) =>
  r.replace(/\/+$/, ''),
);
const result = await madge(roots, { baseDir: '.', fileExtensions: ['ts'] });
const graph = result.obj();

/** The graph of the files under `root`, named from it; a file outside it is named '../...'. */
function graphUnder(root) {
  const inside = (file) => file.startsWith(`${root}/`);
  const name = (file) => (inside(file) ? file.slice(root.length + 1) : `../${file}`);
  return Object.fromEntries(
    Object.entries(graph)
      .filter(([file]) => inside(file))
      .map(([file, deps]) => [name(file), deps.map(name)]),
  );
}

const folderOf = (file) => (file.includes('/') ? file.split('/')[0] : '(top)');

/** The cycles between the folders directly under a root, in its graph. */
function folderCyclesIn(rootGraph) {
  const folders = new Map();
  for (const [file, deps] of Object.entries(rootGraph))
    for (const dep of deps) {
      const [from, to] = [folderOf(file), folderOf(dep)];
      if (from === to || to.startsWith('..')) continue;
      if (!folders.has(from)) folders.set(from, new Map());
      if (!folders.get(from).has(to)) folders.get(from).set(to, `${file} -> ${dep}`);
    }

  /** The shortest folder path from `from` back to `start`, as edges, or null. */
  function pathBack(start, from) {
    const queue = [[from, []]];
    const seen = new Set([from]);
    while (queue.length) {
      const [at, edges] = queue.shift();
      for (const [to, edge] of folders.get(at) ?? []) {
        if (to === start) return [...edges, edge];
        if (seen.has(to)) continue;
        seen.add(to);
        queue.push([to, [...edges, edge]]);
      }
    }
    return null;
  }

  const cycles = [];
  for (const [start, out] of [...folders].sort())
    for (const [to, edge] of out) {
      const back = pathBack(start, to);
      const names = back && [start, to, ...back.map((e) => folderOf(e.split(' -> ')[1]))];
      if (back && names.slice(0, -1).every((n) => n >= start))
        cycles.push(`${names.join(' > ')}: ${[edge, ...back].join(', ')}`);
    }
  return cycles;
}

let found = 0;
for (const c of result.circular()) {
  console.log(`file cycle: ${c.join(' > ')}`);
  found++;
}
for (const root of roots) {
  const rootGraph = graphUnder(root);
  const folderCycles = folderCyclesIn(rootGraph);
  for (const c of folderCycles) console.log(`folder cycle in ${root}: ${c}`);
  found += folderCycles.length;
  const fileCycles = result.circular().filter((c) => c.some((f) => f.startsWith(`${root}/`)));
  console.log(
    `${Object.keys(rootGraph).length} files in ${root}: ${fileCycles.length} file cycles, ${folderCycles.length} folder cycles`,
  );
}
process.exit(found > 0 ? 1 : 0);
