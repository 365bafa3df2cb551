//! Property: whatever sequence of `set_op` calls a coordinator makes, an operation once done
//! stays done with its first finisher and time, and every other operation holds the state of
//! its last call.

mod common;

use common::journal_with_run;
use flexteam_journal::OpState;
use proptest::prelude::*;

const OPS: [&str; 3] = ["a", "b", "c"];

fn call() -> impl Strategy<Value = (usize, usize, Option<u8>)> {
    (
        0..OPS.len(),
        0..OpState::ALL.len(),
        proptest::option::of(0_u8..3),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn done_operations_never_leave_done(calls in proptest::collection::vec(call(), 0..40)) {
        let (mut journal, run) = journal_with_run();
        // What each operation must hold: state, by, t; `None` until its first call.
        let mut expected: [(OpState, Option<String>, f64); 3] =
            std::array::from_fn(|_| (OpState::Waiting, None, 0.0));
        for (i, (op, state, by)) in calls.into_iter().enumerate() {
            let state = OpState::ALL[state];
            let by = by.map(|b| format!("robot-{b}"));
            let t = i as f64;
            journal.set_op(run, OPS[op], state, by.as_deref(), t).expect("set_op");
            if expected[op].0 != OpState::Done {
                expected[op] = (state, by, t);
            }
            let stored = journal.ops(run).expect("ops");
            for (k, (id, state, by, t)) in stored.into_iter().enumerate() {
                prop_assert_eq!(id, OPS[k]);
                prop_assert_eq!((state, by, t), expected[k].clone());
            }
        }
    }
}
