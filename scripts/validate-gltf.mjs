// Validates glTF/GLB files with the Khronos glTF validator (npm package
// `gltf-validator`) and prints one JSON line per file:
// {"file", "errors", "warnings", "infos", "messages": [{code, message, pointer, severity}]}.
// Exit status 0 when every file was read (the caller judges the counts).
// Usage: NODE_PATH=<node_modules> node scripts/validate-gltf.mjs FILE...
import { createRequire } from 'module';
import { readFile } from 'fs/promises';
import path from 'path';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');

for (const file of process.argv.slice(2)) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 100,
    externalResourceFunction: (uri) => readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const issues = report.issues;
  console.log(JSON.stringify({
    file,
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    messages: issues.messages.map(({ code, message, pointer, severity }) => ({ code, message, pointer, severity })),
  }));
}
