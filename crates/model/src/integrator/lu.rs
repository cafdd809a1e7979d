//! Dense LU factorisation with partial pivoting for the implicit integrator's
//! small fixed-size systems: const-generic arrays, allocation-free.
//!
//! Why not faer (already a dependency, for the modal analysis): measured with
//! `cargo bench -p spurdyn-model --bench lu` (BENCHMARKS.md, "Dense LU:
//! hand-written against faer"), faer 0.24 is slower at these sizes even at its
//! best (low-level `lu_in_place` / `solve_in_place`, sequential, preallocated
//! workspace, no allocation): at N = 10, the integrator's reduced rate matrix,
//! 1.4x per factorisation (against [`factor`] plus [`to_columns`]) and
//! 2.7-4x per solve (about 330 against 85-120 ns); at N = 21, the unreduced
//! block, 1.3-1.4x and 2.3x. faer's `Mat::partial_piv_lu` and its
//! `solve_in_place` allocate and cost 3x and 5x. Per 10 s run (20-40 thousand
//! factorisations, about 360 thousand solves) faer would add 80-100 ms, about
//! 20 % of the fast integrator's CPU. The likely reason: faer's routines take
//! any size, stride and layout and choose their kernels at run time, which at
//! 10 x 10 costs more than the arithmetic; these loops have their bounds fixed
//! at compile time and vectorise as they stand. The factorisation also stays a
//! plain `Copy` array the integrator's serialised state holds as is.
//!
//! Public for the benchmark against faer and the tests; the integrators are
//! its only users.

/// Factorises `a` (row-major, `a[r][c]`) in place: L below the diagonal with a
/// unit diagonal, U on and above it; `pivot[k]` is the row swapped into row k.
/// Returns false if a pivot is zero (singular matrix).
pub fn factor<const N: usize>(a: &mut [[f64; N]; N], pivot: &mut [usize; N]) -> bool {
    factor_leading(a, pivot, N)
}

/// The number `n` such that `a` is block diagonal: a full leading `n x n`
/// block and a diagonal trailing one (every off-diagonal entry in a row or
/// column at or beyond `n` exactly zero). The integrator's systems are so
/// while the states it orders last are coupled to nothing but themselves.
pub fn leading_block<const N: usize>(a: &[[f64; N]; N]) -> usize {
    let mut n = N;
    while n > 0 {
        let k = n - 1;
        let alone = (0..N).all(|j| j == k || (a[k][j] == 0.0 && a[j][k] == 0.0));
        if !alone {
            break;
        }
        n = k;
    }
    n
}

/// [`factor`] of a matrix whose rows and columns from `n` on hold only their
/// diagonal entry ([`leading_block`]): the leading block is eliminated, the
/// trailing diagonal kept as it is. The same numbers as [`factor`], which
/// would only subtract zeros there.
pub fn factor_leading<const N: usize>(
    a: &mut [[f64; N]; N],
    pivot: &mut [usize; N],
    n: usize,
) -> bool {
    for (k, p) in pivot.iter_mut().enumerate().skip(n) {
        *p = k;
        if a[k][k] == 0.0 {
            return false;
        }
    }
    for k in 0..n {
        let p = (k..n)
            .max_by(|&x, &y| a[x][k].abs().total_cmp(&a[y][k].abs()))
            .unwrap_or(k);
        pivot[k] = p;
        if a[p][k] == 0.0 {
            return false;
        }
        a.swap(k, p);
        let inv = 1.0 / a[k][k];
        let (top, rest) = a.split_at_mut(k + 1);
        let row_k = &top[k];
        for row in rest[..n - k - 1].iter_mut() {
            let l = row[k] * inv;
            row[k] = l;
            if l != 0.0 {
                for (x, u) in row[k + 1..n].iter_mut().zip(&row_k[k + 1..n]) {
                    *x -= l * u;
                }
            }
        }
    }
    true
}

/// The transpose of a row-major factorisation with the diagonal inverted: the
/// column-major layout [`solve`] reads.
pub fn to_columns<const N: usize>(rows: &[[f64; N]; N]) -> [[f64; N]; N] {
    let mut columns = [[0.0; N]; N];
    columns_into(rows, &mut columns);
    columns
}

/// [`to_columns`] into `columns`, which it overwrites (no copy of the
/// result).
pub fn columns_into<const N: usize>(rows: &[[f64; N]; N], columns: &mut [[f64; N]; N]) {
    for (c, column) in columns.iter_mut().enumerate() {
        for (r, x) in column.iter_mut().enumerate() {
            *x = if r == c { 1.0 / rows[r][c] } else { rows[r][c] };
        }
    }
}

/// Solves `LU x = b` in place for a factorisation from [`factor`] stored by
/// [`to_columns`]: both substitutions run as `axpy`s over contiguous columns,
/// which the compiler vectorises (row-wise dot products it may not reorder).
pub fn solve<const N: usize>(columns: &[[f64; N]; N], pivot: &[usize; N], b: &mut [f64; N]) {
    solve_leading(columns, pivot, b, N)
}

/// [`solve`] for a factorisation from [`factor_leading`] with leading block
/// `n`: the substitutions run over the leading block, the trailing diagonal
/// divides.
pub fn solve_leading<const N: usize>(
    columns: &[[f64; N]; N],
    pivot: &[usize; N],
    b: &mut [f64; N],
    n: usize,
) {
    for (k, &p) in pivot.iter().enumerate().take(n) {
        b.swap(k, p);
    }
    for c in 0..n {
        let x = b[c];
        if x != 0.0 {
            for (bi, l) in b[c + 1..n].iter_mut().zip(&columns[c][c + 1..n]) {
                *bi -= l * x;
            }
        }
    }
    for c in (n..N).rev() {
        b[c] *= columns[c][c];
    }
    for c in (0..n).rev() {
        // The diagonal holds 1/U[c][c]: a multiply, not a divide, on this
        // dependency chain.
        let x = b[c] * columns[c][c];
        b[c] = x;
        for (bi, u) in b[..c].iter_mut().zip(&columns[c][..c]) {
            *bi -= u * x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trailing_diagonal_block_is_found_and_solved_like_the_whole() {
        // A full 5 x 5 block and a diagonal 3 x 3 one: the same solution as
        // the dense elimination, to the bit.
        const N: usize = 8;
        let a: [[f64; N]; N] = std::array::from_fn(|r| {
            std::array::from_fn(|c| match (r < 5, c < 5) {
                (true, true) => {
                    ((r * 7 + c * 3) % 11) as f64 - 5.0 + if r == c { 0.1 } else { 0.0 }
                }
                _ if r == c => 2.0 + r as f64,
                _ => 0.0,
            })
        });
        assert_eq!(leading_block(&a), 5);
        let b: [f64; N] = std::array::from_fn(|i| (i as f64 * 0.37).sin());
        let (mut dense, mut split) = (a, a);
        let (mut p_dense, mut p_split) = ([0; N], [0; N]);
        assert!(factor(&mut dense, &mut p_dense));
        assert!(factor_leading(&mut split, &mut p_split, 5));
        let (mut x_dense, mut x_split) = (b, b);
        solve(&to_columns(&dense), &p_dense, &mut x_dense);
        solve_leading(&to_columns(&split), &p_split, &mut x_split, 5);
        assert_eq!(x_dense.map(f64::to_bits), x_split.map(f64::to_bits));
        // One coupling into the trailing block makes it part of the leading one.
        let mut coupled = a;
        coupled[6][2] = 1.0;
        assert_eq!(leading_block(&coupled), 7);
    }

    #[test]
    fn solves_a_pivoting_system_to_round_off() {
        // A diagonally weak matrix that needs row exchanges.
        const N: usize = 21;
        let a: [[f64; N]; N] = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                ((r * 7 + c * 3) % 11) as f64 - 5.0 + if r == c { 0.1 } else { 0.0 }
            })
        });
        let x: [f64; N] = std::array::from_fn(|i| (i as f64 * 0.37).sin());
        let mut b: [f64; N] = std::array::from_fn(|r| (0..N).map(|c| a[r][c] * x[c]).sum());
        let mut lu = a;
        let mut pivot = [0; N];
        assert!(factor(&mut lu, &mut pivot));
        solve(&to_columns(&lu), &pivot, &mut b);
        for i in 0..N {
            assert!((b[i] - x[i]).abs() < 1e-9, "{i}: {} vs {}", b[i], x[i]);
        }
    }
}
