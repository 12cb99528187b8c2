use cdock_core::allocation::*;
use cdock_core::coulomb::*;
use cdock_core::thruster::*;
use nalgebra::Vector3;
use std::time::Instant;

fn main() {
    let thr = Electrospray::six_axis(0.5e-3, 1500.0, 5e5).unwrap();
    let layout = ThrusterLayout::try_new(&thr).unwrap();
    let spheres = SpherePair::try_new(1.0, 1.0).unwrap();
    let coul = CoulombInteraction::try_new(spheres, CoulombModel::PointCharge).unwrap();
    let mut cfg = AllocatorConfig::new(layout, coul, 20e3, 20e3);
    cfg.gun = Some(ChargeGun::try_new(GunKind::Electron, 30e3, 3e-3).unwrap());
    let mut a = ActiveSetAllocator::try_new(cfg).unwrap();
    let mut c = ClarabelAllocator::try_new(cfg).unwrap();
    let mut s = SimplifiedAllocator::try_new(cfg).unwrap();
    let d = Demand::new(
        Vector3::new(1e-4, 2e-5, -3e-5),
        Vector3::new(0.0, 10.0, 0.0),
    );
    let t = Instant::now();
    for _ in 0..1000 {
        a.allocate(&d).unwrap();
    }
    println!("GI loop {:?} per alloc", t.elapsed() / 1000);
    let d = Demand::new(Vector3::new(5e-3, 3e-4, 0.0), Vector3::new(3.0, 10.0, 1.0));
    let t = Instant::now();
    for _ in 0..200 {
        a.allocate(&d).unwrap();
    }
    println!("GI infeasible loop {:?} per alloc", t.elapsed() / 200);
    let t = Instant::now();
    for _ in 0..1000 {
        s.allocate(&d).unwrap();
    }
    println!("simplified loop {:?} per alloc", t.elapsed() / 1000);
    for (f, pos) in [
        (
            Vector3::new(1e-4, 2e-5, -3e-5),
            Vector3::new(0.0, 10.0, 0.0),
        ),
        (Vector3::new(1e-5, 0.0, 0.0), Vector3::new(0.0, 50.0, 0.0)),
        (Vector3::new(5e-4, 3e-4, 0.0), Vector3::new(3.0, 10.0, 1.0)),
        (Vector3::new(5e-3, 3e-4, 0.0), Vector3::new(3.0, 10.0, 1.0)),
    ] {
        let d = Demand::new(f, pos);
        let t = Instant::now();
        let ra = a.allocate(&d);
        let ta = t.elapsed();
        let t = Instant::now();
        let rc = c.allocate(&d);
        let tc = t.elapsed();
        let rs = s.allocate(&d);
        println!(
            "GI {:?}\n   {:?}",
            ta,
            ra.map(|x| (
                x.chaser_potential_v,
                x.target_potential_v,
                x.objective,
                x.status,
                x.force_residual_rtn_n.norm(),
                x.charge_balance_residual_a,
                x.gun_current_a
            ))
        );
        println!(
            "CL {:?}\n   {:?}",
            tc,
            rc.map(|x| (
                x.chaser_potential_v,
                x.target_potential_v,
                x.objective,
                x.status,
                x.force_residual_rtn_n.norm(),
                x.charge_balance_residual_a,
                x.gun_current_a
            ))
        );
        println!(
            "S  {:?}",
            rs.map(|x| (
                x.chaser_potential_v,
                x.target_potential_v,
                x.objective,
                x.status
            ))
        );
    }
}

#[allow(dead_code)]
pub fn bench_loop() {}
