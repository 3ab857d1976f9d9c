// The extension's entry point without VS Code: `server.js` directly, and `extension.js` with
// stand-ins for the `vscode` and `vscode-languageclient/node` modules. Run by `npm test`.
'use strict';

const test = require('node:test');
const assert = require('node:assert');
const fs = require('fs');
const os = require('os');
const path = require('path');
const Module = require('module');
const { findOnPath, resolveServer, serverOptions, clientOptions } = require('../server');

const posix = process.platform !== 'win32';
const scratch = [];
test.after(() => scratch.forEach((d) => fs.rmSync(d, { recursive: true, force: true })));

function tempDir(prefix) {
  const d = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
  scratch.push(d);
  return d;
}

/** A folder with an executable `regusc` and a non-executable `regusc` beside it. */
function fakeInstall() {
  const root = tempDir('regus-vscode-');
  const bin = path.join(root, 'bin');
  const notExec = path.join(root, 'not-exec');
  fs.mkdirSync(bin);
  fs.mkdirSync(notExec);
  fs.writeFileSync(path.join(bin, 'regusc'), '#!/bin/sh\n', { mode: 0o755 });
  fs.writeFileSync(path.join(notExec, 'regusc'), '#!/bin/sh\n', { mode: 0o644 });
  return { root, bin, notExec };
}

test('finds regusc on PATH, skipping files it cannot execute', { skip: !posix }, () => {
  const { root, bin, notExec } = fakeInstall();
  const env = { PATH: ['', path.join(root, 'missing'), notExec, bin].join(':') };
  assert.strictEqual(findOnPath('regusc', env, 'linux'), path.join(bin, 'regusc'));
  assert.strictEqual(findOnPath('regusc', { PATH: notExec }, 'linux'), null);
  assert.strictEqual(findOnPath('regusc', {}, 'linux'), null);
  assert.strictEqual(resolveServer(undefined, env, 'linux'), path.join(bin, 'regusc'));
  assert.strictEqual(resolveServer('  ', env, 'linux'), path.join(bin, 'regusc'));
  assert.strictEqual(resolveServer('/opt/regusc', env, 'linux'), '/opt/regusc');
  assert.strictEqual(resolveServer(undefined, { PATH: '' }, 'linux'), null);
});

test('on Windows, PATHEXT extensions are tried', () => {
  const dir = tempDir('regus-vscode-win-');
  fs.writeFileSync(path.join(dir, 'regusc.EXE'), '');
  const env = { Path: dir, PATHEXT: '.COM;.EXE' };
  assert.strictEqual(findOnPath('regusc', env, 'win32'), path.join(dir, 'regusc.EXE'));
});

test('server and client options', () => {
  assert.deepStrictEqual(serverOptions('/x/regusc'), {
    run: { command: '/x/regusc', args: ['lsp'] },
    debug: { command: '/x/regusc', args: ['lsp'] },
  });
  const opts = clientOptions('karel');
  assert.deepStrictEqual(
    opts.documentSelector.map((s) => [s.scheme, s.language]),
    [
      ['file', 'regus'],
      ['untitled', 'regus'],
    ],
  );
  assert.deepStrictEqual(opts.initializationOptions, { env: 'karel' });
  assert.deepStrictEqual(clientOptions(undefined).initializationOptions, { env: '' });
});

/** Load a fresh `extension.js` with stand-ins for VS Code; returns it and what it did. */
function loadExtension(settings, pathVar) {
  const seen = { messages: [], clients: [] };
  const vscode = {
    workspace: { getConfiguration: (section) => ({ get: (key) => settings[`${section}.${key}`] }) },
    window: {
      showInformationMessage: (m) => seen.messages.push(m),
      showErrorMessage: (m) => seen.messages.push(m),
    },
  };
  class LanguageClient {
    constructor(id, name, server, client) {
      Object.assign(this, { id, name, server, client, started: false, stopped: false });
      seen.clients.push(this);
    }
    async start() {
      this.started = true;
    }
    async stop() {
      this.stopped = true;
    }
  }
  const load = Module._load;
  Module._load = function (request, ...rest) {
    if (request === 'vscode') return vscode;
    if (request === 'vscode-languageclient/node') return { LanguageClient };
    return load.call(this, request, ...rest);
  };
  const file = require.resolve('../extension');
  delete require.cache[file];
  const savedPath = process.env.PATH;
  process.env.PATH = pathVar;
  try {
    return { ext: require(file), seen, restore: () => { Module._load = load; process.env.PATH = savedPath; } };
  } catch (e) {
    Module._load = load;
    process.env.PATH = savedPath;
    throw e;
  }
}

test('activate starts `regusc lsp` from PATH, and deactivate stops it', { skip: !posix }, async () => {
  const { bin } = fakeInstall();
  const { ext, seen, restore } = loadExtension({ 'regus.env': 'karel' }, bin);
  try {
    const context = { subscriptions: [] };
    await ext.activate(context);
    assert.strictEqual(seen.clients.length, 1);
    const c = seen.clients[0];
    assert.strictEqual(c.id, 'regus');
    assert.deepStrictEqual(c.server.run, { command: path.join(bin, 'regusc'), args: ['lsp'] });
    assert.deepStrictEqual(c.client.initializationOptions, { env: 'karel' });
    assert.ok(c.started);
    assert.deepStrictEqual(seen.messages, []);
    await ext.deactivate();
    assert.ok(c.stopped);
  } finally {
    restore();
  }
});

test('without regusc, activate says so and starts nothing', async () => {
  const { ext, seen, restore } = loadExtension({}, '');
  try {
    await ext.activate({ subscriptions: [] });
    assert.strictEqual(seen.clients.length, 0);
    assert.strictEqual(seen.messages.length, 1);
    assert.match(seen.messages[0], /regusc.*not on PATH/);
  } finally {
    restore();
  }
});

test('the regus.server.path setting wins over PATH', async () => {
  const { ext, seen, restore } = loadExtension({ 'regus.server.path': '/opt/regusc/bin/regusc' }, '');
  try {
    await ext.activate({ subscriptions: [] });
    assert.strictEqual(seen.clients[0].server.run.command, '/opt/regusc/bin/regusc');
  } finally {
    restore();
  }
});
