//! Gait figures of the quadruped on a flat floor: per direction, the mean distance per move along
//! it, the final lateral drift, the torso's lowest up·z and the flips, over `episodes` runs of
//! `moves` moves (seeds 0..episodes).
//!
//! `cargo run --release --example ant_gait -- [episodes] [moves] [key=value ...]` where a key is
//! a field of `quadruped::Gait` (angles in degrees).

use regusc::domains::ant::quadruped::{Gait, Quadruped};
use regusc::domains::ant::Heading;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let episodes: u64 = args.first().and_then(|a| a.parse().ok()).unwrap_or(20);
    let moves: u64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(800);
    let mut g = Gait::DEFAULT;
    for kv in args.iter().skip(2) {
        let (k, v) = kv.split_once('=').expect("key=value");
        let v: f64 = v.parse().expect("a number");
        assert!(g.set(k, v), "unknown key {k}");
    }
    println!("{g:?}");
    if let Some(every) = std::env::var("TURNS").ok().and_then(|v| v.parse().ok()) {
        turns(g, episodes, moves, every);
        return;
    }
    let trace = std::env::var_os("TRACE").is_some();
    println!("| direction | m/move | sd | max |lateral| (m) | mean |lateral| | min up·z | flips | steps/s |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|");
    for h in Heading::ALL {
        let (hx, hy) = h.unit();
        let mut dist = Vec::new();
        let (mut lat_max, mut lat_sum, mut up_min, mut flips) = (0.0f64, 0.0, 1.0f64, 0);
        let (mut yaw_sum, mut yaw_n) = (0.0, 0.0);
        let mut steps = 0;
        let t = Instant::now();
        for seed in 0..episodes {
            let mut q = Quadruped::new(0.0, 0.0, &[], seed, 1.0, g);
            let (x0, y0) = q.position();
            for _ in 0..moves {
                q.step(h);
                if trace && seed == 0 && q.physics_steps().is_multiple_of(100) {
                    let (x, y) = q.position();
                    eprintln!(
                        "{} t {:.1} x {:.2} y {:.2} z {:.3} up {:.3} yaw {:.3}",
                        h.name(),
                        q.physics_steps() as f64 * 0.01,
                        x,
                        y,
                        q.height(),
                        q.up_z(),
                        q.yaw()
                    );
                }
                up_min = up_min.min(q.up_z());
                yaw_sum += q.yaw().abs();
                yaw_n += 1.0;
                let (x, y) = q.position();
                let lat = (-hy * (x - x0) + hx * (y - y0)).abs();
                lat_max = lat_max.max(lat);
                if q.flipped() {
                    break;
                }
            }
            steps += q.physics_steps();
            let (x, y) = q.position();
            lat_sum += (-hy * (x - x0) + hx * (y - y0)).abs();
            if q.flipped() {
                flips += 1;
            }
            dist.push((hx * (x - x0) + hy * (y - y0)) / moves as f64);
        }
        let secs = t.elapsed().as_secs_f64();
        let n = dist.len() as f64;
        let mean = dist.iter().sum::<f64>() / n;
        let sd = (dist.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt();
        println!(
            "| {} | {:.4} | {:.4} | {:.2} | {:.2} | {:.3} | {} | {:.0} | {:.2} |",
            h.name(),
            mean,
            sd,
            lat_max,
            lat_sum / n,
            up_min,
            flips,
            steps as f64 / secs,
            yaw_sum / yaw_n
        );
    }
}

/// Walks with a heading turned left or right every `every` moves (the turns from a seeded
/// stream), as a maze program does: the mean advance per move along the heading of the moment
/// and the flips.
fn turns(g: Gait, episodes: u64, moves: u64, every: u64) {
    let (mut adv, mut n, mut flips, mut up_min) = (0.0, 0.0, 0, 1.0f64);
    for seed in 0..episodes {
        let mut q = Quadruped::new(0.0, 0.0, &[], seed, 1.0, g);
        let mut h = Heading::ALL[seed as usize % 4];
        let mut bits = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        for m in 0..moves {
            if m > 0 && m % every == 0 {
                bits ^= bits << 13;
                bits ^= bits >> 7;
                bits ^= bits << 17;
                h = if bits & 1 == 0 { h.left() } else { h.right() };
            }
            let (x0, y0) = q.position();
            q.step(h);
            let (x, y) = q.position();
            let (hx, hy) = h.unit();
            adv += hx * (x - x0) + hy * (y - y0);
            n += 1.0;
            up_min = up_min.min(q.up_z());
            if q.flipped() {
                flips += 1;
                break;
            }
        }
    }
    println!(
        "turns every {every} moves: {:.4} m per move along the heading, {flips} flips in {episodes} episodes, min up·z {up_min:.3}",
        adv / n
    );
}
