use super::*;

#[test]
fn show() {
    for t in Task::ALL {
        for seed in [1u64, 2] {
            let w = t.generate(seed);
            eprintln!("{} {seed}\n{}", t.name(), render::ascii(&w, false));
        }
    }
}
