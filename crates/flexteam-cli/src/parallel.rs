//! Running independent jobs on every core, results in job order, with a progress bar on a terminal: shared by `simulate --runs` and `bench`.

use anyhow::Result;
use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `f` applied to every item, on all cores; results in item order, whatever order the
/// threads finished in, so the output does not depend on the machine. `unit` names the
/// items on the progress bar ("runs"), which appears only when standard error is a
/// terminal and there is more than one item.
pub fn map<T, R, F>(items: &[T], unit: &str, f: F) -> Result<Vec<R>>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync,
{
    let n = items.len();
    let workers = std::thread::available_parallelism()
        .map(|p| p.get())
        .unwrap_or(1)
        .min(n.max(1));
    let bar = (n > 1 && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(n as u64);
        let template = format!("{{bar:40}} {{pos}}/{{len}} {unit}, {{eta}} left");
        if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
            bar.set_style(style);
        }
        bar
    });
    // Each thread takes the next job when it is free, so long and short jobs balance.
    let next = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<R>>> = Mutex::new((0..n).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(item) = items.get(i) else {
                        break;
                    };
                    let r = f(item);
                    if let Ok(mut slots) = slots.lock() {
                        slots[i] = Some(r);
                    }
                    if let Some(b) = &bar {
                        b.inc(1);
                    }
                }
            });
        }
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let slots = slots
        .into_inner()
        .map_err(|_| anyhow::anyhow!("a worker thread failed"))?;
    slots
        .into_iter()
        .enumerate()
        .map(|(i, r)| r.ok_or_else(|| anyhow::anyhow!("job {} did not finish", i + 1)))
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn results_come_in_item_order() {
        let items: Vec<u64> = (0..100).collect();
        let out = super::map(&items, "jobs", |&x| x * x).expect("all jobs finish");
        assert_eq!(out, items.iter().map(|x| x * x).collect::<Vec<_>>());
        let none: Vec<u64> = Vec::new();
        assert!(
            super::map(&none, "jobs", |&x| x)
                .expect("nothing to do")
                .is_empty()
        );
    }
}
