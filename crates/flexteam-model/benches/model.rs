//! Criterion benchmark: read, check and generate conditions for generated palletizing models.
//!
//! Sizes are counted in operations (two per bottle: bottle and lid). The target is
//! under 200 ms at 10,000 operations, growing linearly: compare the 1,000 and 10,000 figures.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use flexteam_model::{Registry, conditions, generate, write};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let registry = Registry::default();
    let mut group = c.benchmark_group("read-check-conditions");
    group.sample_size(10);
    for ops in [1_000usize, 10_000] {
        let src = write::to_xml(&generate::palletizing(ops / 2, false));
        group.throughput(Throughput::Elements(ops as u64));
        group.bench_with_input(BenchmarkId::from_parameter(ops), &src, |b, src| {
            b.iter(|| {
                let out = conditions::supplement(black_box(src), &registry);
                black_box(out.map(|s| s.len()).unwrap_or(0))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
