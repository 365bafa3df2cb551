//! The list schedule is a valid schedule, between the lower bound and Graham's bound, and
//! the critical path agrees with an independent longest-path computation, on random graphs.

use flexteam_schedule::Problem;
use proptest::prelude::*;

/// A random DAG: `n` operations with whole-second durations (so sums are exact), edges
/// from lower to higher index, with repeats.
fn dag() -> impl Strategy<Value = (Vec<f64>, Vec<(usize, usize)>)> {
    (1usize..40).prop_flat_map(|n| {
        let durations = prop::collection::vec((0u32..20).prop_map(f64::from), n);
        let edges = prop::collection::vec((0..n, 0..n), 0..3 * n).prop_map(|e| {
            e.into_iter()
                .filter(|(a, b)| a != b)
                .map(|(a, b)| (a.min(b), a.max(b)))
                .collect::<Vec<_>>()
        });
        (durations, edges)
    })
}

/// Longest path by relaxing every edge n times (Bellman-Ford on negated weights): slow,
/// simple, and sharing nothing with the crate's topological-order code.
fn longest_path(d: &[f64], edges: &[(usize, usize)]) -> f64 {
    let mut finish: Vec<f64> = d.to_vec();
    for _ in 0..d.len() {
        for &(a, b) in edges {
            finish[b] = finish[b].max(finish[a] + d[b]);
        }
    }
    finish.into_iter().fold(0.0, f64::max)
}

proptest! {
    #[test]
    fn critical_path_is_the_longest_path((d, edges) in dag()) {
        let p = Problem::new(d.clone(), &edges).expect("acyclic");
        let cp = p.critical_path();
        prop_assert_eq!(cp.length_s, longest_path(&d, &edges));
        // Its operations form a path of edges whose durations add up to its length.
        let sum: f64 = cp.ops.iter().map(|&v| d[v]).sum();
        prop_assert_eq!(sum, cp.length_s);
        for w in cp.ops.windows(2) {
            prop_assert!(edges.contains(&(w[0], w[1])), "{:?} is not an edge", w);
        }
        if let Some(&first) = cp.ops.first() {
            prop_assert!(p.predecessors(first).is_empty());
        }
        if let Some(&last) = cp.ops.last() {
            prop_assert!(p.successors(last).is_empty());
        }
    }

    #[test]
    fn list_schedule_is_valid_and_within_bounds((d, edges) in dag(), k in 1usize..8) {
        let p = Problem::new(d.clone(), &edges).expect("acyclic");
        let s = p.list_schedule(k).expect("agents");
        let n = d.len();
        prop_assert_eq!(s.agents.len(), k.min(n));
        let mut start = vec![f64::NAN; n];
        let mut end = vec![f64::NAN; n];
        for slots in &s.agents {
            for w in slots.windows(2) {
                prop_assert!(w[0].end_s <= w[1].start_s, "overlap on one agent: {:?}", w);
            }
            for slot in slots {
                prop_assert!(start[slot.op].is_nan(), "operation {} scheduled twice", slot.op);
                prop_assert_eq!(slot.end_s, slot.start_s + d[slot.op]);
                start[slot.op] = slot.start_s;
                end[slot.op] = slot.end_s;
            }
        }
        prop_assert!(start.iter().all(|s| !s.is_nan()), "an operation was never scheduled");
        for &(a, b) in &edges {
            prop_assert!(end[a] <= start[b], "{} -> {} violated", a, b);
        }
        prop_assert_eq!(s.makespan_s, end.iter().copied().fold(0.0, f64::max));

        let cp = p.critical_path().length_s;
        let work = p.total_work();
        let lb = p.lower_bound(k);
        prop_assert_eq!(lb, cp.max(work / k as f64));
        prop_assert!(s.makespan_s >= lb - 1e-9, "{} < lower bound {}", s.makespan_s, lb);
        let kf = k as f64;
        let graham = work / kf + (1.0 - 1.0 / kf) * cp;
        prop_assert!(s.makespan_s <= graham + 1e-9, "{} > Graham's bound {}", s.makespan_s, graham);
    }

    #[test]
    fn one_agent_does_all_the_work_and_enough_agents_follow_the_critical_path((d, edges) in dag()) {
        let p = Problem::new(d.clone(), &edges).expect("acyclic");
        prop_assert_eq!(p.list_schedule(1).expect("agents").makespan_s, p.total_work());
        let cp = p.critical_path().length_s;
        prop_assert_eq!(p.list_schedule(d.len()).expect("agents").makespan_s, cp);
        prop_assert_eq!(p.list_schedule(1_000_000_000).expect("agents").makespan_s, cp);
    }

    #[test]
    fn cycles_are_refused((d, mut edges) in dag(), back in any::<prop::sample::Index>()) {
        prop_assume!(!edges.is_empty());
        let (a, b) = *back.get(&edges);
        edges.push((b, a));
        match Problem::new(d, &edges) {
            Err(flexteam_schedule::ScheduleError::Cycle { ops }) => {
                prop_assert!(!ops.is_empty());
                // Consecutive operations, and the last back to the first, are edges.
                for i in 0..ops.len() {
                    let e = (ops[i], ops[(i + 1) % ops.len()]);
                    prop_assert!(edges.contains(&e), "{:?} is not an edge", e);
                }
            }
            other => prop_assert!(false, "not refused: {:?}", other.map(|p| p.len())),
        }
    }
}
