// Validates glTF files with the Khronos glTF-Validator (the npm package gltf-validator,
// pinned in package-lock.json and installed by scripts/setup into tests/gltf/node_modules).
// Usage: node validate.mjs FILE...
// Prints each file's counts of errors, warnings, infos and hints with every error and
// warning, and exits 1 when any file has an error or a warning (2 when it cannot run).
import { readFile } from 'node:fs/promises';
import path from 'node:path';

let validator;
try {
  validator = await import('gltf-validator');
} catch (e) {
  console.error('validate.mjs: gltf-validator is not installed in tests/gltf/node_modules: run scripts/setup');
  process.exit(2);
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE...');
  process.exit(2);
}

let failed = false;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`${file}: cannot read it: ${e.message}`);
    failed = true;
    continue;
  }
  const dir = path.dirname(file);
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    // A relative URI (a .gltf's .bin beside it) is read from the file's folder; nothing else.
    externalResourceFunction: async (uri) => {
      const name = decodeURIComponent(uri);
      if (path.isAbsolute(name) || name.split(/[\\/]/).includes('..') || /^[a-z][a-z0-9+.-]*:/i.test(name)) {
        throw new Error(`external resource ${uri} is not a file beside ${file}`);
      }
      return new Uint8Array(await readFile(path.join(dir, name)));
    },
  });
  const issues = report.issues;
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints`);
  for (const m of issues.messages) {
    if (m.severity <= 1) {
      console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code} at ${m.pointer ?? ''}: ${m.message}`);
    }
  }
  if (issues.numErrors > 0 || issues.numWarnings > 0) failed = true;
}
process.exit(failed ? 1 : 0);
