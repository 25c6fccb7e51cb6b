//! A reference from tables: joint angles at given times (any strictly
//! increasing times), splined with rates and accelerations.
//!
//! - Angles only: a cubic spline through them, twice continuously
//!   differentiable: natural ends (zero second derivative) or, for a periodic
//!   table, periodic (the last row repeats the first, and the spline closes on it).
//! - Angles and rates: the cubic Hermite interpolant of both (exact rates at
//!   the rows, continuous first derivative).
//! - Angles, rates and accelerations: the quintic Hermite interpolant of all
//!   three (exact at the rows, continuous second derivative).
//!
//! One table is read on the run's clock ([`TimeBase::Run`]: a pinned run, a
//! motion planned ahead) or on the step's ([`TimeBase::Step`]: the same table
//! every step, restarting at each touchdown); a list of tables, one per step
//! ([`TableReference::per_step`]), gives each step its own (a log's reference
//! replayed). A periodic table wraps. A table that does not repeat is read
//! within its times, and by continuing its end interval's polynomial up to one
//! interval beyond them (a touchdown between a step's start and its first row);
//! further out the reference fails, naming the time: nothing is held or clamped
//! silently.

use icub_dynamics::Model;
use icub_dynamics::nalgebra::Vector6;

use super::signal::thomas;
use super::{GaitError, RefSample, Reference, TableError};

/// Which clock a table's times are on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeBase {
    /// The time since the run began (s).
    #[default]
    Run,
    /// The time since the current step began (s).
    Step,
}

/// One table as given: times, angles and optionally rates and accelerations.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Times (s), strictly increasing; at least 2 rows (3 if periodic).
    pub t_s: Vec<f64>,
    /// Joint angles (rad), one row per time.
    pub q: Vec<Vector6<f64>>,
    /// Joint rates (rad/s) at the rows, or `None` for the spline's own.
    pub qd: Option<Vec<Vector6<f64>>>,
    /// Joint accelerations (rad/s^2) at the rows (only with `qd`): the quintic Hermite.
    pub qdd: Option<Vec<Vector6<f64>>>,
    /// The last row repeats the first and the table repeats with period `t_s[n-1] - t_s[0]`.
    pub periodic: bool,
}

/// One table, splined (see the module docs).
#[derive(Clone, Debug, PartialEq)]
struct Spline {
    t: Vec<f64>,
    q: Vec<Vector6<f64>>,
    /// Rates at the rows: given, or the spline's slopes.
    qd: Vec<Vector6<f64>>,
    /// Accelerations at the rows when given (quintic Hermite).
    qdd: Option<Vec<Vector6<f64>>>,
    periodic: bool,
}

impl Spline {
    /// The spline of `table` (number `index` of a per-step list), checked row by row.
    fn new(table: Table, index: Option<usize>) -> Result<Spline, TableError> {
        let Table { t_s: t, q, qd, qdd, periodic } = table;
        let n = t.len();
        let needed = 2 + periodic as usize;
        if n < needed {
            return Err(TableError::TooFewRows { table: index, rows: n, needed });
        }
        if qdd.is_some() && qd.is_none() {
            return Err(TableError::AccelerationWithoutRate { table: index });
        }
        for (field, rows) in [("q", Some(&q)), ("qd", qd.as_ref()), ("qdd", qdd.as_ref())] {
            let Some(rows) = rows else { continue };
            if rows.len() != n {
                return Err(TableError::RowCount { table: index, field, rows: rows.len(), expected: n });
            }
            for (row, v) in rows.iter().enumerate() {
                if let Some(column) = v.iter().position(|x| !x.is_finite()) {
                    return Err(TableError::NonFinite { table: index, field, row, column, value: v[column] });
                }
            }
        }
        if let Some(row) = t.iter().position(|x| !x.is_finite()) {
            return Err(TableError::NonFinite { table: index, field: "t_s", row, column: 0, value: t[row] });
        }
        if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(TableError::NotIncreasing { table: index, row: i + 1, time_s: t[i + 1], previous_s: t[i] });
        }
        if periodic {
            for (field, rows) in [("q", Some(&q)), ("qd", qd.as_ref()), ("qdd", qdd.as_ref())] {
                if let Some(rows) = rows {
                    let gap = (rows[0] - rows[n - 1]).amax();
                    if gap > 1e-9 {
                        return Err(TableError::NotClosed { table: index, field, gap });
                    }
                }
            }
        }
        let qd = qd.unwrap_or_else(|| spline_slopes(&t, &q, periodic));
        Ok(Spline { t, q, qd, qdd, periodic })
    }

    fn span_s(&self) -> f64 {
        self.t[self.t.len() - 1] - self.t[0]
    }

    /// The reference at `time_s` on the table's clock.
    fn at(&self, time_s: f64) -> Result<RefSample, TableError> {
        let (t, n) = (&self.t, self.t.len());
        let mut x = time_s;
        if self.periodic {
            x = t[0] + (x - t[0]).rem_euclid(self.span_s());
        } else if !(x >= 2.0 * t[0] - t[1] && x <= 2.0 * t[n - 1] - t[n - 2]) {
            return Err(TableError::Outside { time_s, first_s: t[0], last_s: t[n - 1] });
        }
        // The interval holding x (the end ones continued just outside the table).
        let i = t.partition_point(|&ti| ti <= x).clamp(1, n - 1) - 1;
        let h = t[i + 1] - t[i];
        let s = (x - t[i]) / h;
        Ok(match &self.qdd {
            None => hermite3(s, h, [&self.q[i], &self.qd[i], &self.q[i + 1], &self.qd[i + 1]]),
            Some(a) => hermite5(s, h, [&self.q[i], &self.qd[i], &a[i], &self.q[i + 1], &self.qd[i + 1], &a[i + 1]]),
        })
    }
}

/// A reference from one table or one table per step (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct TableReference {
    tables: Vec<Spline>,
    time_base: TimeBase,
    /// Per-step tables: the table of the current step.
    per_step: bool,
    current: usize,
}

impl TableReference {
    /// One table on the clock `time_base`. Errors name the field, row and column.
    pub fn new(table: Table, time_base: TimeBase) -> Result<Self, GaitError> {
        let spline = Spline::new(table, None)?;
        Ok(TableReference { tables: vec![spline], time_base, per_step: false, current: 0 })
    }

    /// Table `k` for step `k` (the run's first step is 0, each touchdown begins the
    /// next), each on the step's clock. A step past the last table fails the
    /// reference. Errors name the table, field, row and column.
    pub fn per_step(tables: Vec<Table>) -> Result<Self, GaitError> {
        if tables.is_empty() {
            return Err(TableError::Empty.into());
        }
        let tables = tables.into_iter().enumerate().map(|(i, t)| Spline::new(t, Some(i))).collect::<Result<_, _>>()?;
        Ok(TableReference { tables, time_base: TimeBase::Step, per_step: true, current: 0 })
    }

    /// The first table's first row: angles (rad) and rates (rad/s), the state a
    /// run on it starts from.
    pub fn start(&self) -> (Vector6<f64>, Vector6<f64>) {
        (self.tables[0].q[0], self.tables[0].qd[0])
    }

    /// The current table's reference at `time_s` on its clock.
    pub fn at(&self, time_s: f64) -> Result<RefSample, GaitError> {
        Ok(self.tables[self.current].at(time_s)?)
    }
}

/// The cubic Hermite interpolant on one interval (`s` in [0, 1], length `h`).
fn hermite3(s: f64, h: f64, [y0, v0, y1, v1]: [&Vector6<f64>; 4]) -> RefSample {
    let (s2, s3) = (s * s, s * s * s);
    let (h00, h10, h01, h11) = (2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2);
    let (d00, d10, d01, d11) = (6.0 * s2 - 6.0 * s, 3.0 * s2 - 4.0 * s + 1.0, -6.0 * s2 + 6.0 * s, 3.0 * s2 - 2.0 * s);
    let (a00, a10, a01, a11) = (12.0 * s - 6.0, 6.0 * s - 4.0, -12.0 * s + 6.0, 6.0 * s - 2.0);
    RefSample {
        q: y0 * h00 + v0 * (h * h10) + y1 * h01 + v1 * (h * h11),
        qd: (y0 * d00 + y1 * d01) / h + v0 * d10 + v1 * d11,
        qdd: (y0 * a00 + y1 * a01) / (h * h) + (v0 * a10 + v1 * a11) / h,
    }
}

/// The quintic Hermite interpolant on one interval (angles, rates, accelerations at both ends).
fn hermite5(s: f64, h: f64, [y0, v0, a0, y1, v1, a1]: [&Vector6<f64>; 6]) -> RefSample {
    // q(s) = Σ c_k s^k with the six end conditions, in the interval's own time s.
    let (v0h, v1h, a0h, a1h) = (v0 * h, v1 * h, a0 * (h * h), a1 * (h * h));
    let c3 = (y1 - y0) * 10.0 - v0h * 6.0 - v1h * 4.0 - a0h * 1.5 + a1h * 0.5;
    let c4 = (y0 - y1) * 15.0 + v0h * 8.0 + v1h * 7.0 + a0h * 1.5 - a1h;
    let c5 = (y1 - y0) * 6.0 - (v0h + v1h) * 3.0 - a0h * 0.5 + a1h * 0.5;
    let (s2, s3) = (s * s, s * s * s);
    let q = y0 + v0h * s + a0h * (0.5 * s2) + c3 * s3 + c4 * (s3 * s) + c5 * (s3 * s2);
    let dq = v0h + a0h * s + c3 * (3.0 * s2) + c4 * (4.0 * s3) + c5 * (5.0 * s3 * s);
    let ddq = a0h + c3 * (6.0 * s) + c4 * (12.0 * s2) + c5 * (20.0 * s3);
    RefSample { q, qd: dq / h, qdd: ddq / (h * h) }
}

/// The slopes of the C2 cubic spline through `(t, q)`: natural ends, or periodic.
fn spline_slopes(t: &[f64], q: &[Vector6<f64>], periodic: bool) -> Vec<Vector6<f64>> {
    let n = t.len();
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let d: Vec<Vector6<f64>> = (0..n - 1).map(|i| (q[i + 1] - q[i]) / h[i]).collect();
    // Rows sub m[i-1] + diag m[i] + sup m[i+1] = r: the second derivative continuous at i.
    let (mut sub, mut diag, mut sup) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut r = vec![Vector6::zeros(); n];
    for i in 1..n - 1 {
        (sub[i], diag[i], sup[i]) = (h[i], 2.0 * (h[i - 1] + h[i]), h[i - 1]);
        r[i] = (d[i - 1] * h[i] + d[i] * h[i - 1]) * 3.0;
    }
    if !periodic {
        // Natural ends: zero second derivative at the first and last row.
        (diag[0], sup[0], r[0]) = (2.0, 1.0, d[0] * 3.0);
        (sub[n - 1], diag[n - 1], r[n - 1]) = (1.0, 2.0, d[n - 2] * 3.0);
        return solve_columns(&r, |col| thomas(&sub, &diag, &sup, col));
    }
    // Periodic: unknowns m[0..n-1) with m[n-1] = m[0]; row 0 joins the last interval to the first.
    let m = n - 1;
    (sub[0], diag[0], sup[0]) = (h[0], 2.0 * (h[m - 1] + h[0]), h[m - 1]);
    r[0] = (d[m - 1] * h[0] + d[0] * h[m - 1]) * 3.0;
    let mut slopes = solve_columns(&r[..m], |col| cyclic(&sub[..m], &diag[..m], &sup[..m], col));
    slopes.push(slopes[0]);
    slopes
}

/// Solves one scalar system per joint: `solve` turns a right-hand side into its solution in place.
fn solve_columns(r: &[Vector6<f64>], mut solve: impl FnMut(&mut [f64])) -> Vec<Vector6<f64>> {
    let mut out = vec![Vector6::zeros(); r.len()];
    let mut col = vec![0.0; r.len()];
    for j in 0..6 {
        col.iter_mut().zip(r).for_each(|(c, ri)| *c = ri[j]);
        solve(&mut col);
        out.iter_mut().zip(&col).for_each(|(o, c)| o[j] = *c);
    }
    out
}

/// Solves the cyclic tridiagonal system (corners `sub[0]` in the last column
/// and `sup[n-1]` in the first) in place, by the Sherman-Morrison correction of
/// two tridiagonal solves.
fn cyclic(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &mut [f64]) {
    let n = diag.len();
    let (alpha, beta, gamma) = (sup[n - 1], sub[0], -diag[0]);
    let mut d = diag.to_vec();
    d[0] -= gamma;
    d[n - 1] -= alpha * beta / gamma;
    thomas(sub, &d, sup, rhs);
    let mut z = vec![0.0; n];
    (z[0], z[n - 1]) = (gamma, alpha);
    thomas(sub, &d, sup, &mut z);
    let fact = (rhs[0] + rhs[n - 1] * beta / gamma) / (1.0 + z[0] + z[n - 1] * beta / gamma);
    rhs.iter_mut().zip(&z).for_each(|(x, zi)| *x -= fact * zi);
}

impl Reference for TableReference {
    fn begin_step(&mut self, _: &Model, step: usize, _: &Vector6<f64>, _: &Vector6<f64>) -> Result<(), GaitError> {
        if self.per_step {
            if step >= self.tables.len() {
                return Err(TableError::NoTableForStep { step, tables: self.tables.len() }.into());
            }
            self.current = step;
        }
        Ok(())
    }

    fn sample(&self, t_step_s: f64) -> Result<RefSample, GaitError> {
        self.at(t_step_s)
    }

    fn sample_at(&self, t_s: f64, t_step_s: f64) -> Result<RefSample, GaitError> {
        self.at(match self.time_base {
            TimeBase::Run => t_s,
            TimeBase::Step => t_step_s,
        })
    }

    fn period_s(&self) -> Option<f64> {
        let t = &self.tables[0];
        (!self.per_step && t.periodic).then(|| t.span_s())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(x: f64) -> Vector6<f64> {
        Vector6::from_fn(|i, _| (x * (i + 1) as f64).sin())
    }

    fn run_table(
        t: &[f64],
        q: Vec<Vector6<f64>>,
        qd: Option<Vec<Vector6<f64>>>,
        qdd: Option<Vec<Vector6<f64>>>,
    ) -> TableReference {
        TableReference::new(Table { t_s: t.to_vec(), q, qd, qdd, periodic: false }, TimeBase::Run).unwrap()
    }

    /// The interpolants are exact at the rows and their derivatives agree with
    /// finite differences of the angles.
    #[test]
    fn splines_hit_the_rows_and_differentiate_consistently() {
        let t: Vec<f64> = (0..40).map(|k| 0.05 * k as f64 + 0.002 * ((k * 7) % 5) as f64).collect();
        let q: Vec<_> = t.iter().map(|&x| row(x)).collect();
        let qd: Vec<_> =
            t.iter().map(|&x| Vector6::from_fn(|i, _| (i + 1) as f64 * (x * (i + 1) as f64).cos())).collect();
        let qdd: Vec<_> = t
            .iter()
            .map(|&x| Vector6::from_fn(|i, _| -(((i + 1) * (i + 1)) as f64) * (x * (i + 1) as f64).sin()))
            .collect();
        let tables = [
            run_table(&t, q.clone(), None, None),
            run_table(&t, q.clone(), Some(qd.clone()), None),
            run_table(&t, q.clone(), Some(qd.clone()), Some(qdd.clone())),
        ];
        for (k, table) in tables.iter().enumerate() {
            for (i, &ti) in t.iter().enumerate().skip(1).take(37) {
                assert!((table.at(ti).unwrap().q - q[i]).amax() < 1e-12, "table {k}: row {i}");
                let tm = ti + 0.01;
                let e = 1e-6;
                let (a, b, c) = (table.at(tm - e).unwrap(), table.at(tm).unwrap(), table.at(tm + e).unwrap());
                assert!(((c.q - a.q) / (2.0 * e) - b.qd).amax() < 1e-6, "table {k}: rate at {tm}");
                assert!(((c.qd - a.qd) / (2.0 * e) - b.qdd).amax() < 1e-4, "table {k}: acceleration at {tm}");
            }
        }
        // The natural spline's rates at the first row are its own slope, not rest.
        let first = tables[0].at(t[0]).unwrap();
        assert!((first.qd - qd[0]).amax() < 0.05 && first.qd.amax() > 0.5, "{:?}", first.qd);
        // Given rates and accelerations are met exactly; the quintic follows the sine closely.
        assert!((tables[2].at(t[0]).unwrap().qd - qd[0]).amax() < 1e-12);
        assert!((tables[2].at(t[10]).unwrap().qd - qd[10]).amax() < 1e-12);
        assert!((tables[2].at(t[10]).unwrap().qdd - qdd[10]).amax() < 1e-9);
        assert!((tables[2].at(0.9).unwrap().q - row(0.9)).amax() < 1e-6);
    }

    /// The natural spline's slopes solve the continuity equations: the second
    /// derivative from either side of an interior row agrees, and is zero at the ends.
    #[test]
    fn the_natural_spline_is_c2_with_free_ends() {
        let t = [0.0, 0.3, 0.45, 1.0, 1.2, 2.0];
        let q: Vec<_> = t.iter().map(|&x| row(x) * 2.0 + Vector6::repeat(x * x)).collect();
        let table = run_table(&t, q, None, None);
        for &ti in &t[1..5] {
            let (l, r) = (table.at(ti - 1e-9).unwrap(), table.at(ti + 1e-9).unwrap());
            assert!((l.qdd - r.qdd).amax() < 1e-5, "C2 at {ti}");
        }
        assert!(table.at(0.0).unwrap().qdd.amax() < 1e-9 && table.at(2.0).unwrap().qdd.amax() < 1e-9);
    }

    #[test]
    fn a_periodic_spline_closes_smoothly_and_wraps() {
        let period = 2.0;
        let t: Vec<f64> = (0..=50).map(|k| period * k as f64 / 50.0).collect();
        let w = 2.0 * std::f64::consts::PI / period;
        let q: Vec<_> = t.iter().map(|&x| Vector6::repeat((w * x).sin())).collect();
        let table =
            TableReference::new(Table { t_s: t, q, periodic: true, ..Table::default() }, TimeBase::Run).unwrap();
        let (start, end) = (table.at(0.0).unwrap(), table.at(period - 1e-12).unwrap());
        assert!((start.qd - end.qd).amax() < 1e-8 && (start.qdd - end.qdd).amax() < 1e-6, "C2 at the seam");
        assert!((start.qd[0] - w).abs() < 1e-3, "the slope of the sine");
        assert!((table.at(0.3).unwrap().q - table.at(0.3 + 3.0 * period).unwrap().q).amax() < 1e-12, "wraps");
        assert_eq!(table.period_s(), Some(period));
    }

    /// Just outside the table the end interval continues; further out the reference fails.
    #[test]
    fn outside_the_table_it_continues_one_interval_then_fails() {
        let t: Vec<f64> = (0..11).map(|k| 0.1 * k as f64).collect();
        let q: Vec<_> = t.iter().map(|&x| Vector6::repeat(x * x)).collect();
        let qd: Vec<_> = t.iter().map(|&x| Vector6::repeat(2.0 * x)).collect();
        let table = run_table(&t, q, Some(qd), None);
        // The cubic Hermite reproduces the parabola, continued too.
        let r = table.at(-0.05).unwrap();
        assert!((r.q[0] - 0.0025).abs() < 1e-12 && (r.qd[0] + 0.1).abs() < 1e-12, "{r:?}");
        assert!((table.at(1.08).unwrap().q[0] - 1.08 * 1.08).abs() < 1e-12);
        let e = table.at(1.25).unwrap_err().to_string();
        assert!(e.contains("1.25") && e.contains("outside"), "{e}");
        assert!(table.at(-0.2).is_err() && table.at(f64::NAN).is_err());
    }

    /// Per-step tables: each step reads its own on the step's clock; a step past the last fails.
    #[test]
    fn per_step_tables_follow_the_steps() {
        let model = Model::new(icub_dynamics::Params::icub()).unwrap();
        let step = |c: f64| Table { t_s: vec![0.0, 0.5, 1.0], q: vec![Vector6::repeat(c); 3], ..Table::default() };
        let mut r = TableReference::per_step(vec![step(1.0), step(2.0)]).unwrap();
        let z = Vector6::zeros();
        assert_eq!(r.sample_at(7.0, 0.2).unwrap().q[0], 1.0);
        r.begin_step(&model, 1, &z, &z).unwrap();
        assert_eq!(r.sample_at(7.0, 0.2).unwrap().q[0], 2.0);
        let e = r.begin_step(&model, 2, &z, &z).unwrap_err().to_string();
        assert!(e.contains("step 2") && e.contains("0..2"), "{e}");
        assert_eq!(r.period_s(), None);
    }

    #[test]
    fn bad_tables_name_the_field_row_and_column() {
        let q = vec![Vector6::zeros(); 3];
        let table = |t: Vec<f64>, q: Vec<Vector6<f64>>, periodic| {
            TableReference::new(Table { t_s: t, q, periodic, ..Table::default() }, TimeBase::Run)
                .unwrap_err()
                .to_string()
        };
        let e = table(vec![0.0, 1.0, 1.0], q.clone(), false);
        assert!(e.contains("`t_s` row 2") && e.contains("(1 s)"), "{e}");
        let e = table(vec![0.0, 1.0], q.clone(), false);
        assert!(e.contains("`q` has 3 rows"), "{e}");
        let mut bad = q.clone();
        bad[1][4] = f64::NAN;
        let e = table(vec![0.0, 1.0, 2.0], bad, false);
        assert!(e.contains("`q` row 1, column 4"), "{e}");
        let mut open = q.clone();
        open[2][0] = 0.1;
        let e = table(vec![0.0, 1.0, 2.0], open, true);
        assert!(e.contains("periodic"), "{e}");
        let e = TableReference::per_step(vec![Table::default(), Table::default()]).unwrap_err().to_string();
        assert!(e.contains("table 0") && e.contains("0 rows"), "{e}");
        let with_qdd =
            Table { t_s: vec![0.0, 1.0], q: q[..2].to_vec(), qdd: Some(q[..2].to_vec()), ..Table::default() };
        assert!(TableReference::new(with_qdd, TimeBase::Run).unwrap_err().to_string().contains("`qdd` needs `qd`"));
    }
}
