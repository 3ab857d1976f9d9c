/// The synthesizer's completer allocates and frees many small programs and world copies; mimalloc
/// keeps that off glibc's slow paths (`bench/synth-seeds.md`, its notes).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    regusc::cli::main()
}
