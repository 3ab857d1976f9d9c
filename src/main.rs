fn main() -> std::process::ExitCode {
    regusc::cli::main()
}
