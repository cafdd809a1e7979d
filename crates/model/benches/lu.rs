//! Dense LU with partial pivoting for the fast integrator's systems: the
//! hand-written `integrator::lu` against faer 0.24, at N = 10 (the reduced
//! rate matrix the integrator factorises) and N = 21 (the unreduced coupled
//! block): `cargo bench -p spurdyn-model --bench lu`.
//!
//! The matrix is like the integrator's `W = I - gh J`: the identity plus a
//! symmetric positive stiffness-like part and a nonsymmetric damping-like
//! part, well conditioned. The integrator builds it as a row-major
//! `[[f64; N]; N]` each time, so every factorisation below starts from that
//! array (its copy is inside each timed iteration, for all methods alike), and
//! every solve from a `[f64; N]` right-hand side. Timed:
//!
//! - factor: `hand` = [`lu::factor`] on a copy of the array; `hand + columns`
//!   adds [`lu::to_columns`], which is what the integrator does per
//!   factorisation; `faer Mat::partial_piv_lu` = the high-level API, including
//!   the copy into a fresh `Mat` and its allocations (L, U, permutations,
//!   workspace); `faer lu_in_place col-major` = the low-level
//!   `linalg::lu::partial_pivoting::factor::lu_in_place` on a preallocated
//!   column-major `Mat` the array is copied into, with preallocated
//!   permutations and workspace (no allocation); `faer lu_in_place row-major`
//!   = the same on a copy of the array itself viewed as a row-major matrix (no
//!   conversion, no allocation).
//! - solve (one right-hand side, an existing factorisation): `hand` =
//!   [`lu::solve`]; `faer PartialPivLu::solve_in_place` = the high-level API on
//!   a `ColMut` view of the array (it allocates its small workspace per call);
//!   `faer solve_in_place col-major` / `row-major` = the low-level
//!   `linalg::lu::partial_pivoting::solve::solve_in_place` with the packed
//!   factorisation from the matching factor variant and a preallocated
//!   workspace.
//!
//! Before timing, every faer variant's solution is checked against the
//! hand-written one to 1e-12 relative (and both against the known solution),
//! so the comparison is of equal work.

use std::array;
use std::hint::black_box;

use criterion::Criterion;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor as faer_factor, solve as faer_solve};
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::perm::PermRef;
use faer::{ColMut, Mat, MatMut, MatRef, Par};
use spurdyn_model::integrator::lu;

/// A fixed pseudo-random sequence in [-1, 1) (xorshift64).
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// `I + (10 / N) R R^T + 3 Q` with `R`, `Q` uniform in [-1, 1): a symmetric
/// positive stiffness-like part and a nonsymmetric perturbation large enough
/// that pivoting exchanges rows (4 of 10, 12 of 21), still well conditioned
/// (the solutions come out to 1e-14 relative).
fn matrix<const N: usize>() -> [[f64; N]; N] {
    let mut noise = Noise(0x2545_f491_4f6c_dd1d ^ N as u64);
    let r: [[f64; N]; N] = array::from_fn(|_| array::from_fn(|_| noise.next()));
    let q: [[f64; N]; N] = array::from_fn(|_| array::from_fn(|_| noise.next()));
    array::from_fn(|i| {
        array::from_fn(|j| {
            let rr: f64 = (0..N).map(|k| r[i][k] * r[j][k]).sum();
            f64::from(u8::from(i == j)) + 10.0 / N as f64 * rr + 3.0 * q[i][j]
        })
    })
}

/// Largest difference relative to the largest entry of `reference`.
fn relative_difference(x: &[f64], reference: &[f64]) -> f64 {
    let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = x
        .iter()
        .zip(reference)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    diff / scale
}

/// faer's low-level factorisation of `m` in place with caller-held
/// permutations and workspace: no allocation. Returns the permutation as faer
/// uses it in the solve.
fn faer_lu_in_place<'p, const N: usize>(
    m: MatMut<'_, f64>,
    perm: &'p mut [usize; N],
    perm_inv: &'p mut [usize; N],
    stack: &mut MemStack,
) -> PermRef<'p, usize> {
    faer_factor::lu_in_place(m, perm, perm_inv, Par::Seq, stack, Default::default()).1
}

/// faer's low-level solve with the packed factorisation `lu` (L strictly below
/// the diagonal, U on and above: each triangular solve reads only its own
/// triangle) and a caller-held workspace.
fn faer_solve_in_place<const N: usize>(
    lu: MatRef<'_, f64>,
    perm: PermRef<'_, usize>,
    b: &mut [f64; N],
    stack: &mut MemStack,
) {
    faer_solve::solve_in_place(
        lu,
        lu,
        perm,
        ColMut::from_slice_mut(b).as_mat_mut(),
        Par::Seq,
        stack,
    );
}

/// The array as faer's row-major view (no copy).
fn rows<const N: usize>(m: &[[f64; N]; N]) -> MatRef<'_, f64> {
    MatRef::from_row_major_slice(m.as_flattened(), N, N)
}

fn bench_size<const N: usize>(c: &mut Criterion) {
    let a = matrix::<N>();
    let x_true: [f64; N] = array::from_fn(|i| (i as f64 * 0.37).sin() + 0.5);
    let rhs: [f64; N] = array::from_fn(|r| (0..N).map(|c| a[r][c] * x_true[c]).sum());

    // Hand-written.
    let mut hand_lu = a;
    let mut hand_pivot = [0usize; N];
    assert!(lu::factor(&mut hand_lu, &mut hand_pivot), "nonsingular");
    let swaps = hand_pivot
        .iter()
        .enumerate()
        .filter(|&(k, &p)| k != p)
        .count();
    let hand_columns = lu::to_columns(&hand_lu);
    let mut x_hand = rhs;
    lu::solve(&hand_columns, &hand_pivot, &mut x_hand);

    // faer, high level.
    let faer_high: PartialPivLu<f64> = Mat::from_fn(N, N, |r, c| a[r][c]).partial_piv_lu();
    let mut x_high = rhs;
    faer_high.solve_in_place(ColMut::from_slice_mut(&mut x_high));

    // faer, low level, column-major Mat and row-major view of the array.
    let req =
        faer_factor::lu_in_place_scratch::<usize, f64>(N, N, Par::Seq, Default::default()).or(
            faer_solve::solve_in_place_scratch::<usize, f64>(N, 1, Par::Seq),
        );
    let mut buffer = MemBuffer::new(req);
    let stack = MemStack::new(&mut buffer);
    // The factorisations the solves use, with the permutations lu_in_place
    // returned; the factor benches below work on their own copies.
    let (mut perm_c, mut perm_inv_c) = ([0usize; N], [0usize; N]);
    let mut mat_c = Mat::<f64>::zeros(N, N);
    mat_c.copy_from(rows::<N>(&a));
    let p_c = faer_lu_in_place(mat_c.as_mut(), &mut perm_c, &mut perm_inv_c, stack);
    let mut x_col = rhs;
    faer_solve_in_place(mat_c.as_ref(), p_c, &mut x_col, stack);
    let (mut perm_r, mut perm_inv_r) = ([0usize; N], [0usize; N]);
    let mut arr_r = a;
    let p_r = faer_lu_in_place(
        MatMut::from_row_major_slice_mut(arr_r.as_flattened_mut(), N, N),
        &mut perm_r,
        &mut perm_inv_r,
        stack,
    );
    let mut x_row = rhs;
    faer_solve_in_place(rows::<N>(&arr_r), p_r, &mut x_row, stack);

    let error = relative_difference(&x_hand, &x_true);
    println!(
        "N = {N}: {swaps} row exchanges; hand-written solution {error:.1e} (relative) from the \
         exact one"
    );
    for (name, x) in [
        ("Mat::partial_piv_lu", &x_high),
        ("lu_in_place col-major", &x_col),
        ("lu_in_place row-major", &x_row),
    ] {
        let d = relative_difference(x, &x_hand);
        println!("N = {N}: faer {name} solution {d:.1e} (relative) from the hand-written one");
        assert!(
            d < 1e-12,
            "faer {name} disagrees with the hand-written LU: {d:e}"
        );
    }
    assert!(error < 1e-12, "the hand-written LU is off: {error:e}");

    let mut group = c.benchmark_group(format!("lu N={N}"));
    group.bench_function("factor/hand", |bch| {
        bch.iter(|| {
            let mut m = *black_box(&a);
            let mut pivot = [0usize; N];
            lu::factor(&mut m, &mut pivot);
            black_box((m, pivot))
        })
    });
    group.bench_function("factor/hand + columns", |bch| {
        bch.iter(|| {
            let mut m = *black_box(&a);
            let mut pivot = [0usize; N];
            lu::factor(&mut m, &mut pivot);
            black_box((lu::to_columns(&m), pivot))
        })
    });
    group.bench_function(
        "factor/faer Mat::partial_piv_lu (copy in, allocating)",
        |bch| {
            bch.iter(|| {
                let m = black_box(&a);
                black_box(Mat::from_fn(N, N, |r, c| m[r][c]).partial_piv_lu())
            })
        },
    );
    let mut mat = Mat::<f64>::zeros(N, N);
    let (mut perm, mut perm_inv) = ([0usize; N], [0usize; N]);
    group.bench_function("factor/faer lu_in_place col-major (copy in)", |bch| {
        bch.iter(|| {
            mat.copy_from(rows::<N>(black_box(&a)));
            black_box(faer_lu_in_place(
                mat.as_mut(),
                &mut perm,
                &mut perm_inv,
                stack,
            ));
            black_box(&mat);
        })
    });
    group.bench_function("factor/faer lu_in_place row-major (array view)", |bch| {
        bch.iter(|| {
            let mut m = *black_box(&a);
            black_box(faer_lu_in_place(
                MatMut::from_row_major_slice_mut(m.as_flattened_mut(), N, N),
                &mut perm,
                &mut perm_inv,
                stack,
            ));
            black_box(m);
        })
    });

    group.bench_function("solve/hand", |bch| {
        bch.iter(|| {
            let mut b = *black_box(&rhs);
            lu::solve(&hand_columns, &hand_pivot, &mut b);
            black_box(b)
        })
    });
    group.bench_function("solve/faer PartialPivLu::solve_in_place", |bch| {
        bch.iter(|| {
            let mut b = *black_box(&rhs);
            faer_high.solve_in_place(ColMut::from_slice_mut(&mut b));
            black_box(b)
        })
    });
    group.bench_function("solve/faer solve_in_place col-major", |bch| {
        bch.iter(|| {
            let mut b = *black_box(&rhs);
            faer_solve_in_place(mat_c.as_ref(), p_c, &mut b, stack);
            black_box(b)
        })
    });
    group.bench_function("solve/faer solve_in_place row-major", |bch| {
        bch.iter(|| {
            let mut b = *black_box(&rhs);
            faer_solve_in_place(rows::<N>(&arr_r), p_r, &mut b, stack);
            black_box(b)
        })
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    println!(
        "Dense LU, hand-written (integrator::lu) vs faer 0.24, sequential; each iteration \
         copies the row-major [[f64; N]; N] (factor) or [f64; N] (solve) in; see the bench's \
         doc comment for what each variant includes"
    );
    bench_size::<10>(c);
    bench_size::<21>(c);
}

mod harness {
    #![allow(missing_docs)]
    criterion::criterion_group!(benches, super::benches);
}
criterion::criterion_main!(harness::benches);
