#!/usr/bin/env node
// Validates a .glb/.gltf with the Khronos glTF-Validator (npm package
// gltf-validator, installed by scripts/setup into .tools/) and prints its
// report as JSON. Exit 0 when the file has no errors, 1 when it has, 2 when
// the validator cannot run.
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require(path.join(__dirname, '..', '..', '.tools', 'node_modules', 'gltf-validator'));
} catch (e) {
  console.error('gltf-validator is not installed (run scripts/setup): ' + e.message);
  process.exit(2);
}
const file = process.argv[2];
const data = fs.readFileSync(file);
validator.validateBytes(new Uint8Array(data), {
  uri: path.basename(file),
  maxIssues: 100,
  externalResourceFunction: (uri) => new Promise((resolve, reject) => {
    fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, d) => err ? reject(err.toString()) : resolve(d));
  }),
}).then((report) => {
  console.log(JSON.stringify(report, null, 1));
  process.exit(report.issues.numErrors === 0 ? 0 : 1);
}).catch((e) => {
  console.error('validation failed: ' + e);
  process.exit(2);
});
