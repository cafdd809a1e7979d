//! A smooth function of the roll length tabulated on a uniform grid, read back
//! by four-point (cubic) Lagrange interpolation in O(1).
//!
//! The grid is refined at construction until the interpolant matches the
//! function at the cell midpoints and quarter points to [`TABLE_TOLERANCE`] of
//! the function's largest magnitude, so the lookup error is stated, not assumed.
//! Measuring against the largest magnitude (not pointwise) lets the same table
//! hold functions that cross zero, such as profile errors; for the mesh
//! stiffness, whose minimum is about half its maximum, it is within a factor two
//! of a pointwise relative error.

use serde::Serialize;

/// Error, relative to the largest |value|, the table is refined to at its check
/// points; well below the 1e-6 the dynamic model needs.
pub const TABLE_TOLERANCE: f64 = 1e-8;
/// Coarsest and finest grids tried (intervals).
const INTERVALS: (usize, usize) = (32, 1 << 16);

/// A uniform grid on `[start, end]`: where a point falls on it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    start: f64,
    end: f64,
    inverse_step: f64,
    intervals: usize,
}

/// The four nodes and Lagrange weights that interpolate at one point of a
/// [`Grid`]. Tables on the same grid read one stencil: a lookup of several
/// functions at one point then computes the weights once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stencil {
    first: usize,
    weights: [f64; 4],
}

impl Grid {
    /// The stencil at `s` (the end cells' cubics extend slightly beyond the range).
    #[inline]
    pub fn stencil(&self, s: f64) -> Stencil {
        let t = (s - self.start) * self.inverse_step;
        let last = self.intervals - 2;
        // Truncation instead of floor: they differ only for t < 0, which the
        // clamp maps to the first cell either way (and it avoids a libm call).
        let i = (t as isize).clamp(1, last as isize) as usize;
        let u = t - i as f64;
        let (um1, up1, um2) = (u - 1.0, u + 1.0, u - 2.0);
        // Lagrange weights for nodes at -1, 0, 1, 2.
        let weights = [
            -u * um1 * um2 / 6.0,
            up1 * um1 * um2 / 2.0,
            -up1 * u * um2 / 2.0,
            up1 * u * um1 / 6.0,
        ];
        Stencil {
            first: i - 1,
            weights,
        }
    }
}

/// A tabulated function on `[start, end]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    grid: Grid,
    values: Vec<f64>,
    /// Largest error seen at the check points, relative to the largest |value|.
    pub max_relative_error: f64,
}

impl Table {
    /// Tabulates `f` on `[start, end]` (end > start), doubling the grid until
    /// the check passes.
    pub fn new(f: impl Fn(f64) -> f64, start: f64, end: f64) -> Self {
        let mut n = INTERVALS.0;
        loop {
            let step = (end - start) / n as f64;
            let values: Vec<f64> = (0..=n).map(|i| f(start + i as f64 * step)).collect();
            let mut table = Self {
                grid: Grid {
                    start,
                    end,
                    inverse_step: 1.0 / step,
                    intervals: n,
                },
                values,
                max_relative_error: 0.0,
            };
            let scale = table.values.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
            let worst = (0..n)
                .flat_map(|i| [0.25, 0.5, 0.75].map(|u| start + (i as f64 + u) * step))
                .map(|s| (table.at(s) - f(s)).abs())
                .fold(0.0, f64::max)
                / if scale > 0.0 { scale } else { 1.0 };
            table.max_relative_error = worst;
            if worst <= TABLE_TOLERANCE || n >= INTERVALS.1 {
                return table;
            }
            n *= 2;
        }
    }

    /// Number of grid intervals.
    pub fn intervals(&self) -> usize {
        self.grid.intervals
    }

    /// The grid the table is sampled on.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The interpolated value at `s` (extrapolates the end cubic slightly beyond
    /// the range).
    #[inline]
    pub fn at(&self, s: f64) -> f64 {
        self.read(&self.grid.stencil(s))
    }

    /// The interpolated value at the point of `stencil`, a stencil of this
    /// table's grid.
    #[inline]
    pub fn read(&self, stencil: &Stencil) -> f64 {
        let v = &self.values[stencil.first..stencil.first + 4];
        let w = &stencil.weights;
        w[0] * v[0] + w[1] * v[1] + w[2] * v[2] + w[3] * v[3]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubics_are_reproduced_exactly() {
        let f = |s: f64| 2.0 + s - 0.5 * s * s + 0.25 * s * s * s;
        let t = Table::new(f, -1.0, 2.0);
        assert_eq!(t.intervals(), 32);
        for i in 0..=100 {
            let s = -1.0 + 3.0 * i as f64 / 100.0;
            assert!((t.at(s) - f(s)).abs() < 1e-13);
        }
    }

    #[test]
    fn tables_on_one_grid_read_each_others_stencils_to_the_bit() {
        let f = |s: f64| 1.0 + 0.5 * (7.0 * s).sin();
        let g = |s: f64| 2.0 - 0.3 * (6.0 * s).cos();
        let (a, b) = (Table::new(f, 0.0, 1.0), Table::new(g, 0.0, 1.0));
        assert_eq!(a.grid(), b.grid());
        assert_ne!(a.grid(), Table::new(f, 0.0, 2.0).grid());
        for i in 0..=1000 {
            let s = -0.01 + 1.02 * f64::from(i) / 1000.0;
            let stencil = a.grid().stencil(s);
            assert_eq!(b.read(&stencil).to_bits(), b.at(s).to_bits());
            assert_eq!(a.read(&stencil).to_bits(), a.at(s).to_bits());
        }
    }

    #[test]
    fn functions_crossing_zero_are_tabulated_to_their_scale() {
        let t = Table::new(|s: f64| 3e-6 * (9.0 * s).sin(), 0.0, 1.0);
        assert!(t.intervals() < 4096);
        for i in 0..1000 {
            let s = (i as f64 + 0.37) / 1000.0;
            assert!((t.at(s) - 3e-6 * (9.0 * s).sin()).abs() < 2.0 * TABLE_TOLERANCE * 3e-6);
        }
    }

    #[test]
    fn smooth_functions_meet_the_tolerance_between_nodes() {
        let t = Table::new(|s: f64| 1.0 + 0.5 * (7.0 * s).sin(), 0.0, 1.0);
        for i in 0..1000 {
            let s = (i as f64 + 0.37) / 1000.0;
            let exact = 1.0 + 0.5 * (7.0 * s).sin();
            assert!(((t.at(s) - exact) / exact).abs() < 2.0 * TABLE_TOLERANCE);
        }
    }
}
