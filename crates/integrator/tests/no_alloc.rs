//! Taking steps does not allocate: a counting global allocator around the step loop,
//! with events, resets, mode switches and the variational wrapper.

use integrator::problems::{BouncingBall, FrictionOscillator, HarmonicLevel};
use integrator::{HybridSystem, Integrator, Method, Settings, StepOutcome, Variational};

fn count_allocations<S: HybridSystem>(
    sys: S,
    method: Method,
    x0: &[f64],
    t_end: f64,
) -> (u64, u64) {
    let mut it = Integrator::new(sys, method, Settings::default(), 0.0, x0).unwrap();
    let mut out = vec![0.0; x0.len()];
    let mut events = 0;
    let info = allocation_counter::measure(|| {
        loop {
            match it.step(t_end).unwrap() {
                StepOutcome::ReachedStop { .. } | StepOutcome::Terminated { .. } => break,
                StepOutcome::Events { .. } => events += 1,
                StepOutcome::Step { t } => it.dense_eval(t, &mut out).unwrap(),
            }
        }
    });
    (info.count_total, events)
}

#[test]
fn the_counter_is_live() {
    let info = allocation_counter::measure(|| {
        std::hint::black_box(vec![1.0_f64; 8]);
    });
    assert!(info.count_total >= 1);
}

#[test]
fn stepping_does_not_allocate() {
    for method in Method::ALL {
        let (n, ev) = count_allocations(HarmonicLevel::new(3.0, 0.2), method, &[1.0, 0.0], 20.0);
        assert_eq!(n, 0, "{method:?}: harmonic");
        assert!(ev > 10);
        let (n, ev) =
            count_allocations(BouncingBall::new(9.81, 0.8, 1e-3), method, &[1.0, 0.0], 6.0);
        assert_eq!(n, 0, "{method:?}: ball");
        assert!(ev > 10);
        let var = Variational::new(FrictionOscillator::new(0.1, 1.0));
        let z0 = var.initial_state(&[3.0, 1.0]).unwrap();
        let (n, ev) = count_allocations(var, method, &z0, 20.0);
        assert_eq!(n, 0, "{method:?}: variational friction oscillator");
        assert!(ev > 3);
    }
}
