// README.md and docs/ describe what is: no history phrases ("this release", "last release",
// "two releases ago", "since stop 20", "stop 21"), which belong in CHANGELOG.md and git.
//   node check_prose.mjs SOURCE_DIR
import fs from "node:fs";
import path from "node:path";

const root = process.argv[2];
const pages = ["README.md"];
for (const f of fs.readdirSync(path.join(root, "docs"))) if (f.endsWith(".md")) pages.push(path.join("docs", f));
const banned = /\b(this|last|the last|previous|an earlier) release\b|\breleases? ago\b|\brelease's\b|\bsince stop\b|\bstop \d+\b/i;
const found = [];
for (const page of pages) {
  fs.readFileSync(path.join(root, page), "utf8").split("\n").forEach((line, i) => {
    const m = banned.exec(line);
    if (m) found.push(`${page}:${i + 1}: "${m[0]}": ${line.trim().slice(0, 100)}`);
  });
}
for (const f of found) console.log(`HISTORY ${f}`);
console.log(`${pages.length} pages, ${found.length} history phrases (they belong in CHANGELOG.md)`);
process.exit(found.length === 0 ? 0 : 1);
