//! The cubature of cell probabilities of density targets, per partition: the default fitted
//! cells (64 rings x 32 sectors) and lat-long cells (128 x 64) of a lobe (1-D in the versine),
//! and the same fitted cells of a density given only by a closure (2-D nested), from the pdf to
//! the cell probabilities with their error bound. This is the fixed cost a check of a density
//! target pays before its first direction.
//!
//! `cargo bench --bench cubature`.

use criterion::{criterion_group, criterion_main, Criterion};
use hatbox::stats::partitions::{parse_partition_for, versine_about_z};
use hatbox::targets::{Density, Lobe, Target, Z_AXIS};
use std::hint::black_box;
use std::time::Duration;

fn lobe_target(spec: &str) -> Target {
    Target::parse(spec, Z_AXIS).unwrap()
}

fn cubature(c: &mut Criterion) {
    let mut g = c.benchmark_group("cell probabilities");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    for target in ["vmf:10000", "ggx:0.01", "hg:0.999"] {
        let t = lobe_target(target);
        for cells in ["fitted:64x32", "lat-long:128x64"] {
            let p = parse_partition_for(cells, 0, &t).unwrap();
            g.bench_function(format!("{target} {cells}"), |b| {
                b.iter(|| black_box(p.cell_probabilities(&t).unwrap()))
            });
        }
    }
    let lobe = Lobe::new("vmf", 1e4).unwrap();
    let closure = Target::density(
        Z_AXIS,
        Density::new("vmf:10000 as a closure", move |w| {
            lobe.pdf_versine(versine_about_z(w))
        }),
    );
    let p = parse_partition_for("fitted:64x32", 0, &closure).unwrap();
    g.bench_function("closure vmf:10000 fitted:64x32", |b| {
        b.iter(|| black_box(p.cell_probabilities(&closure).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, cubature);
criterion_main!(benches);
