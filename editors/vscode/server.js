// How the extension finds and starts `regusc lsp`. Plain Node (no `vscode` import), so that
// `tests/extension.test.js` can test it without VS Code.
'use strict';

const fs = require('fs');
const path = require('path');

/** Whether `file` is a file this process may execute. */
function isExecutable(file, platform) {
  try {
    if (!fs.statSync(file).isFile()) {
      return false;
    }
    if (platform !== 'win32') {
      fs.accessSync(file, fs.constants.X_OK);
    }
    return true;
  } catch {
    return false;
  }
}

/**
 * The first executable called `name` in the folders of `env.PATH` (on Windows, with one of the
 * extensions of `env.PATHEXT`), or `null`.
 */
function findOnPath(name, env = process.env, platform = process.platform) {
  const pathVar = env.PATH ?? env.Path ?? '';
  const sep = platform === 'win32' ? ';' : ':';
  const exts =
    platform === 'win32'
      ? ['', ...(env.PATHEXT ?? '.COM;.EXE;.BAT;.CMD').split(';').filter(Boolean)]
      : [''];
  for (const dir of pathVar.split(sep)) {
    if (!dir) {
      continue;
    }
    for (const ext of exts) {
      const candidate = path.join(dir, name + ext);
      if (isExecutable(candidate, platform)) {
        return candidate;
      }
    }
  }
  return null;
}

/**
 * The `regusc` to run: the `regus.server.path` setting if it is set, else `regusc` on PATH, else
 * `null` (the extension then gives highlighting only).
 */
function resolveServer(configuredPath, env = process.env, platform = process.platform) {
  if (typeof configuredPath === 'string' && configuredPath.trim() !== '') {
    return configuredPath.trim();
  }
  return findOnPath('regusc', env, platform);
}

/** The language client's server options: `regusc lsp`, speaking LSP on stdin and stdout. */
function serverOptions(command) {
  const executable = { command, args: ['lsp'] };
  return { run: executable, debug: executable };
}

/** The language client's options: ReGuS files on disk and unsaved, and the server's settings. */
function clientOptions(env) {
  return {
    documentSelector: [
      { scheme: 'file', language: 'regus' },
      { scheme: 'untitled', language: 'regus' },
    ],
    initializationOptions: { env: typeof env === 'string' ? env : '' },
  };
}

module.exports = { findOnPath, resolveServer, serverOptions, clientOptions };
