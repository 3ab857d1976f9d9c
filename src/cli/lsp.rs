//! `regusc lsp`: the language server, on stdin and stdout.

use super::Ctx;

#[derive(clap::Args, Debug)]
pub struct LspArgs {
    /// Accepted for clients that pass it (the server always speaks over stdin/stdout).
    #[arg(long)]
    pub stdio: bool,
}

pub fn lsp(_ctx: &Ctx, _a: LspArgs) -> u8 {
    let stdin = std::io::stdin();
    let code = crate::lsp::serve(stdin.lock(), std::io::stdout().lock());
    u8::from(code != 0)
}
