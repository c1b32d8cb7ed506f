// Import cycles in src/ (or DIR), by madge: between files, and between the folders directly
// under it (a file in src/data/procedural/ counts as src/data/). Prints each cycle; exits 1 if
// there is one. Run: npm run cycles, or node scripts/cycles.mjs DIR
import madge from 'madge';

const root = process.argv[2] ?? 'src';
const result = await madge(root, { fileExtensions: ['ts'] });
const graph = result.obj();
const fileCycles = result.circular();

const folderOf = (file) => (file.includes('/') ? file.split('/')[0] : '(top)');
const folders = new Map();
for (const [file, deps] of Object.entries(graph))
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

const folderCycles = [];
for (const [start, out] of [...folders].sort())
  for (const [to, edge] of out) {
    const back = pathBack(start, to);
    const names = back && [start, to, ...back.map((e) => folderOf(e.split(' -> ')[1]))];
    if (back && names.slice(0, -1).every((n) => n >= start))
      folderCycles.push(`${names.join(' > ')}: ${[edge, ...back].join(', ')}`);
  }

for (const c of fileCycles) console.log(`file cycle: ${c.join(' > ')}`);
for (const c of folderCycles) console.log(`folder cycle: ${c}`);
const files = Object.keys(graph).length;
console.log(
  `${files} files in ${root}: ${fileCycles.length} file cycles, ${folderCycles.length} folder cycles`,
);
process.exit(fileCycles.length + folderCycles.length > 0 ? 1 : 0);
