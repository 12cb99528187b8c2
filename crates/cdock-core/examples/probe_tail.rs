use cdock_core::allocation::{
    ActiveSetAllocator, Allocator, AllocatorConfig, Demand, ThrusterLayout,
};
use cdock_core::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
use cdock_core::thruster::{ChargeGun, Electrospray, GunKind};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

fn cfg(gun: bool) -> AllocatorConfig {
    let thrusters = Electrospray::six_axis(0.5e-3, 1500.0, 5e5).unwrap();
    let layout = ThrusterLayout::try_new(&thrusters).unwrap();
    let spheres = SpherePair::try_new(1.0, 1.0).unwrap();
    let coulomb = CoulombInteraction::try_new(spheres, CoulombModel::PointCharge).unwrap();
    let mut config = AllocatorConfig::new(layout, coulomb, 20e3, 20e3);
    if gun {
        config.gun = Some(ChargeGun::try_new(GunKind::Electron, 30e3, 3e-3).unwrap());
    }
    config
}
fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(2000);
    let mut out = Vec::new();
    let only: Option<(bool, usize)> = std::env::var("ONLY").ok().map(|s| {
        let (g, i) = s.split_once(':').unwrap();
        (g == "1", i.parse().unwrap())
    });
    for gun in [true, false] {
        let mut a = ActiveSetAllocator::try_new(cfg(gun)).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut t = Vec::new();
        for i in 0..n {
            let d = rng.random_range(2.5..100.0);
            let reach = 3f64.sqrt() * 0.5e-3 * (2.0 * 21_500.0 / 5e5_f64).sqrt()
                + 20e3 * 20e3 / (8.987_551_792_3e9 * d * d);
            let f = rng.random_range(0.0..1.2) * reach;
            let dem = Demand::new(unit(&mut rng) * f, unit(&mut rng) * d);
            if let Some((g, k)) = only {
                if g != gun || k != i {
                    continue;
                }
            }
            let mut e = f64::INFINITY;
            let mut r = None;
            for _ in 0..3 {
                a.reset_warm_start();
                let s = Instant::now();
                r = Some(a.allocate(&dem));
                e = e.min(s.elapsed().as_secs_f64() * 1e6);
            }
            let r = r.unwrap();
            if let Ok(x) = &r {
                out.push(format!(
                    "{gun} {i} {:?} {:e} {:e} {:e}",
                    x.status,
                    x.chaser_potential_v,
                    x.target_potential_v,
                    x.thruster_currents_a
                        .iter()
                        .map(|c| c.positive_a * c.positive_a + c.negative_a * c.negative_a)
                        .sum::<f64>()
                        + 1e-3 * x.gun_current_a * x.gun_current_a
                ));
            }
            let st = a.last_search_stats();
            t.push((
                e,
                i,
                format!(
                    "{:?} f/reach={:.3} d={d:.1} vc={:?} {:?}",
                    r.as_ref().map(|x| x.status),
                    f / reach,
                    r.as_ref().map(|x| x.chaser_potential_v),
                    st
                ),
            ));
        }
        if t.is_empty() {
            continue;
        }
        t.sort_by(|a, b| a.0.total_cmp(&b.0));
        let p = |q: f64| t[((t.len() - 1) as f64 * q) as usize].0;
        println!(
            "gun {gun}: median {:.1} p99 {:.1} max {:.1} us",
            p(0.5),
            p(0.99),
            p(1.0)
        );
        for x in t.iter().rev().take(6) {
            println!("  {:.1} us #{} {}", x.0, x.1, x.2);
        }
    }
    std::fs::write(
        std::env::args()
            .nth(2)
            .unwrap_or("/tmp/probe/out.txt".into()),
        out.join("\n"),
    )
    .unwrap();
}
