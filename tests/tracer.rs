//! The tracer's polling contract (issue 8, item 4): `poll` gives the points
//! of `next_point`, in the same order, and no poll does more than one
//! solver step — one continuation step, or one value's solve (Newton from
//! the last good point, then from the static guess, or one cold solve) —
//! measured in residual evaluations, which the work of one step bounds.

use trackturn::SweepVariable;
use trackturn::preset::{builtin, load_builtin};
use trackturn::sweep::{Poll, SweepPoint, Tracer, slip_grid};

/// Drive a tracer by `poll`; the points and the most evaluations of a poll.
fn polled(mut t: Tracer) -> (Vec<SweepPoint>, u64) {
    let (mut points, mut worst) = (vec![], 0);
    loop {
        let before = t.workspace().evaluations;
        let r = t.poll();
        worst = worst.max(t.workspace().evaluations - before);
        match r {
            Poll::Ready(p) => points.push(*p),
            Poll::Pending => {}
            Poll::Done => return (points, worst),
        }
    }
}

fn curves() -> Vec<(String, trackturn::Params, f64)> {
    let bulldozer = load_builtin("model_bulldozer").unwrap().params;
    let mut out: Vec<_> = [1.6, 2.2, 3.2]
        .iter()
        .map(|&k| ("model_bulldozer".to_string(), bulldozer.clone(), k))
        .collect();
    for b in builtin() {
        let p = b.load().unwrap().params;
        let k = p.operation.steering_ratio;
        out.push((b.id.to_string(), p, k));
    }
    out
}

#[test]
fn poll_gives_the_points_of_next_point() {
    for (id, p, k) in curves() {
        let mut t = Tracer::new(&p, k, SweepVariable::OuterSlip, &slip_grid());
        let mut blocking = vec![];
        while let Some(pt) = t.next_point() {
            blocking.push(pt);
        }
        let (by_poll, _) = polled(Tracer::new(&p, k, SweepVariable::OuterSlip, &slip_grid()));
        assert_eq!(blocking, by_poll, "{id} K {k}");
        assert!(
            blocking.len() >= slip_grid().len(),
            "{id} K {k}: every value reported"
        );
    }
}

#[test]
fn no_poll_does_more_than_one_step() {
    // Measured worst: 165 evaluations (a restart at a value of K = 3.2's
    // gap: two Newton runs of 20 iterations with their line searches);
    // 700 leaves room for a cold start with the K homotopy. Before the
    // restart loops were split (99c0c69), one poll of the bulldozer's
    // K = 3.2 curve made 1,496 evaluations: all 13 values of the gap.
    for (id, p, k) in curves() {
        let (_, worst) = polled(Tracer::new(&p, k, SweepVariable::OuterSlip, &slip_grid()));
        println!("{id} K {k}: at most {worst} evaluations in one poll");
        assert!(worst <= 700, "{id} K {k}: a poll made {worst} evaluations");
    }
}
