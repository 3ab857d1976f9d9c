// The VS Code entry point: starts `regusc lsp` as the language server for ReGuS files when a
// `regusc` is found (the `regus.server.path` setting, else PATH). Without one, the package still
// gives highlighting, snippets and editing support.
'use strict';

const vscode = require('vscode');
const { LanguageClient } = require('vscode-languageclient/node');
const { resolveServer, serverOptions, clientOptions } = require('./server');

let client = null;

async function activate(context) {
  const config = vscode.workspace.getConfiguration('regus');
  const command = resolveServer(config.get('server.path'));
  if (command === null) {
    vscode.window.showInformationMessage(
      'ReGuS: `regusc` is not on PATH, so there are no diagnostics, hovers or completion. ' +
        'Install it (`cargo install --path .` in the regusc repository) or set `regus.server.path`.',
    );
    return;
  }
  client = new LanguageClient(
    'regus',
    'ReGuS (regusc lsp)',
    serverOptions(command),
    clientOptions(config.get('env')),
  );
  context.subscriptions.push({ dispose: () => deactivate() });
  try {
    await client.start();
  } catch (e) {
    vscode.window.showErrorMessage(`ReGuS: cannot start \`${command} lsp\`: ${e}`);
  }
}

async function deactivate() {
  if (client !== null) {
    const c = client;
    client = null;
    await c.stop();
  }
}

module.exports = { activate, deactivate };
