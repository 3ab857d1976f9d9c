//! Starting corpora for the fuzz targets, written by `bench/fuzz.sh`: each domain's generated
//! worlds (as `regusc world` writes them) for `world`, the Karel programs in LEAPS for `leaps`, and
//! the repository's programs (with the selector byte of their domain) for `parse_check` and `fmt`.
//!
//!   seeds REPO OUT   (writes OUT/<target>/<n>)

use regusc::cli::env::Env;
use regusc::domains::{ant, fetch, highway, karel, minigrid, ALL};
use std::path::{Path, PathBuf};

fn worlds<D: Env>(selector: u8, out: &mut Vec<Vec<u8>>)
where
    D::State: Clone + Send + Sync,
{
    for task in D::tasks() {
        for seed in 0..2 {
            let mut v = vec![selector];
            v.extend(D::world_text(task, seed).into_bytes());
            out.push(v);
        }
    }
}

fn regus_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            regus_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "regus") {
            out.push(p);
        }
    }
}

fn write(out: &Path, target: &str, inputs: &[Vec<u8>]) {
    let dir = out.join(target);
    std::fs::create_dir_all(&dir).expect("create the seed folder");
    for (i, input) in inputs.iter().enumerate() {
        std::fs::write(dir.join(format!("seed-{i:04}")), input).expect("write a seed");
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (repo, out) = (Path::new(&args[1]), Path::new(&args[2]));
    let mut w = Vec::new();
    worlds::<karel::Karel>(0, &mut w);
    worlds::<minigrid::MiniGrid>(1, &mut w);
    worlds::<highway::Highway>(2, &mut w);
    worlds::<fetch::Fetch>(3, &mut w);
    worlds::<ant::Ant>(4, &mut w);
    write(out, "world", &w);

    let mut files = Vec::new();
    for dir in ["programs", "stdlib", "tests/fixtures"] {
        regus_files(&repo.join(dir), &mut files);
    }
    files.sort();
    let mut programs = Vec::new();
    let mut leaps = Vec::new();
    for f in &files {
        let Ok(text) = std::fs::read_to_string(f) else {
            continue;
        };
        let path = f.to_string_lossy();
        let selector = ALL
            .iter()
            .position(|d| path.contains(&format!("/{}", d.name)))
            .unwrap_or(0) as u8;
        let mut v = vec![selector];
        v.extend(text.as_bytes());
        programs.push(v);
        if selector == 0 {
            let (m, errs) = regusc::syntax::parse(&text, regusc::span::FileId(0));
            if errs.is_empty() {
                if let Ok(l) = regusc::domains::karel::leaps::to_leaps(&m) {
                    leaps.push(l.into_bytes());
                }
            }
            leaps.push(text.into_bytes());
        }
    }
    write(out, "parse_check", &programs);
    write(out, "fmt", &programs);
    write(out, "leaps", &leaps);
    let mut curricula = Vec::new();
    for c in [
        "programs/minigrid/curriculum.json",
        "programs/ant/curriculum.json",
    ] {
        if let Ok(t) = std::fs::read(repo.join(c)) {
            curricula.push(t);
        }
    }
    write(out, "curriculum", &curricula);
}
