// Validates glTF and GLB files with the Khronos glTF-Validator that
// scripts/setup.sh installs in tools/gltf-validator.
//
//   node scripts/validate_gltf.mjs FILE...
//
// Prints one line per file with its issue counts, then each error (code,
// JSON pointer, message) indented, then a total line. Exit status: 0 when no
// file has errors, 1 when any file has errors or cannot be read, 2 on usage.
// External buffers and images are read from the asset's own folder only.

import { createRequire } from 'node:module';
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const validatorEntry = new URL('../tools/gltf-validator/node_modules/gltf-validator/index.js', import.meta.url);

function loadValidator() {
  try {
    return createRequire(import.meta.url)(fileURLToPath(validatorEntry));
  } catch (error) {
    const reason = error.code === 'MODULE_NOT_FOUND' ? 'not installed' : error.message.split('\n')[0];
    console.error(`validate_gltf: cannot load the glTF validator at ${fileURLToPath(validatorEntry)}: ` +
      `${reason}; run scripts/setup.sh to install it`);
    process.exit(1);
  }
}

// A resource uri is read only when it stays inside the asset's folder.
function isSafeRelativeUri(uri) {
  return !uri.includes('..') && !uri.startsWith('/') && !uri.startsWith('\\');
}

function externalResourceReader(assetPath) {
  const assetFolder = path.dirname(path.resolve(assetPath));
  return async (uri) => {
    let decoded;
    try {
      decoded = decodeURIComponent(uri);
    } catch {
      throw new Error(`${assetPath}: resource uri "${uri}" is not valid percent-encoding`);
    }
    if (!isSafeRelativeUri(uri) || !isSafeRelativeUri(decoded)) {
      throw new Error(`${assetPath}: refusing resource uri "${uri}" (must be relative, without '..')`);
    }
    return new Uint8Array(await readFile(path.join(assetFolder, decoded)));
  };
}

const severityNames = ['error', 'warning', 'info', 'hint'];

function describeIssue(issue) {
  const where = issue.pointer ?? (issue.offset !== undefined ? `byte ${issue.offset}` : '');
  const severity = severityNames[issue.severity] ?? `severity ${issue.severity}`;
  return `  ${severity} ${issue.code}${where ? ` at ${where}` : ''}: ${issue.message}`;
}

// Returns {errors, warnings, infos, hints, failed}; prints the file's lines.
async function validateFile(validator, filePath) {
  let bytes;
  try {
    bytes = await readFile(filePath);
  } catch (error) {
    console.log(`${filePath}: cannot read: ${error.message}`);
    return { errors: 0, warnings: 0, infos: 0, hints: 0, failed: true };
  }
  let report;
  try {
    report = await validator.validateBytes(new Uint8Array(bytes), {
      uri: path.basename(filePath),
      maxIssues: 0,
      writeTimestamp: false,
      externalResourceFunction: externalResourceReader(filePath),
    });
  } catch (error) {
    console.log(`${filePath}: validator refused the file: ${error}`);
    return { errors: 0, warnings: 0, infos: 0, hints: 0, failed: true };
  }
  const issues = report.issues;
  const counts = {
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    hints: issues.numHints,
  };
  console.log(`${filePath}: ${counts.errors} errors, ${counts.warnings} warnings, ` +
    `${counts.infos} infos, ${counts.hints} hints`);
  for (const issue of issues.messages) {
    if (issue.severity === 0) console.log(describeIssue(issue));
  }
  return { ...counts, failed: counts.errors > 0 };
}

async function main(files) {
  if (files.length === 0) {
    console.error('usage: node scripts/validate_gltf.mjs FILE.glb|FILE.gltf...');
    return 2;
  }
  const validator = loadValidator();
  const total = { errors: 0, warnings: 0, infos: 0, hints: 0, failedFiles: 0 };
  for (const file of files) {
    const result = await validateFile(validator, file);
    total.errors += result.errors;
    total.warnings += result.warnings;
    total.infos += result.infos;
    total.hints += result.hints;
    if (result.failed) total.failedFiles += 1;
  }
  console.log(`total: ${files.length} files, ${total.failedFiles} failed; ${total.errors} errors, ` +
    `${total.warnings} warnings, ${total.infos} infos, ${total.hints} hints ` +
    `(glTF-Validator ${validator.version()})`);
  return total.failedFiles > 0 ? 1 : 0;
}

process.exitCode = await main(process.argv.slice(2));
