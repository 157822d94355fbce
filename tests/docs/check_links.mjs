// Every relative link in README.md, CHANGELOG.md and docs/*.md must resolve: the file exists
// (relative to the page that links it) and, for "file#anchor" or "#anchor", the page has a
// heading with that anchor (GitHub's rule: lower case, punctuation but '-' and '_' dropped,
// spaces to '-'). Absolute URLs (http:, https:, mailto:) are not checked (no network here).
//   node check_links.mjs SOURCE_DIR
import fs from "node:fs";
import path from "node:path";

const root = process.argv[2];
const pages = ["README.md", "CHANGELOG.md"].filter((p) => fs.existsSync(path.join(root, p)));
for (const f of fs.readdirSync(path.join(root, "docs"))) if (f.endsWith(".md")) pages.push(path.join("docs", f));

const slug = (heading) =>
  heading
    .trim()
    .toLowerCase()
    .replace(/[`*_]/g, (c) => (c === "_" ? "_" : ""))
    .replace(/[^\p{L}\p{N} _-]/gu, "")
    .replace(/ /g, "-");
const anchorsOf = new Map();
const anchors = (page) => {
  if (!anchorsOf.has(page)) {
    const seen = new Map(), set = new Set();
    let fenced = false;
    for (const line of fs.readFileSync(path.join(root, page), "utf8").split("\n")) {
      if (line.startsWith("```")) fenced = !fenced;
      const m = !fenced && /^#{1,6} (.*)$/.exec(line);
      if (!m) continue;
      const base = slug(m[1]);
      const n = seen.get(base) || 0;
      seen.set(base, n + 1);
      set.add(n === 0 ? base : `${base}-${n}`);
    }
    anchorsOf.set(page, set);
  }
  return anchorsOf.get(page);
};

let links = 0;
const broken = [];
for (const page of pages) {
  const text = fs.readFileSync(path.join(root, page), "utf8");
  let fenced = false;
  text.split("\n").forEach((line, i) => {
    if (line.startsWith("```")) fenced = !fenced;
    if (fenced) return;
    for (const m of line.matchAll(/\]\(([^)\s]+)\)/g)) {
      const target = m[1];
      if (/^[a-z]+:/.test(target)) continue;
      ++links;
      const [file, anchor] = target.split("#");
      const resolved = file ? path.normalize(path.join(path.dirname(page), file)) : page;
      if (!fs.existsSync(path.join(root, resolved))) {
        broken.push(`${page}:${i + 1}: ${target}: no file ${resolved}`);
        continue;
      }
      if (anchor !== undefined && resolved.endsWith(".md") && !anchors(resolved).has(anchor)) {
        broken.push(`${page}:${i + 1}: ${target}: no heading #${anchor} in ${resolved}`);
      }
    }
  });
}
for (const b of broken) console.log(`BROKEN ${b}`);
console.log(`${links} relative links in ${pages.length} pages, ${broken.length} broken`);
process.exit(broken.length === 0 ? 0 : 1);
