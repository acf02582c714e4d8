use integrator::Method;
use model::{EventKind, Params};
use studies::run::{EventLog, rotor_integrator};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let r: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(5.0);
    let t_end: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(2000.0);
    let mut p = Params::baseline();
    p.apply_overrides(&[format!("torque_ratio={r}")]).unwrap();
    let mut it = rotor_integrator(&p, Method::Dop853, integrator::Settings::with_tolerances(1e-10, 1e-12)).unwrap();
    let mut log = EventLog::default();
    let t0 = std::time::Instant::now();
    let res = it.integrate(t_end, &mut log);
    println!("{res:?} in {:?}, stats {:?}", t0.elapsed(), it.stats());
    for k in EventKind::ALL { println!("{:>14}: {}", k.name(), log.count(k)); }
    println!("final {:?}", it.state());
}
