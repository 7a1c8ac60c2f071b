//! The weather as a function of time: hourly rows placed at their midpoints and
//! interpolated periodically over the year (TMY3, EPW), or rows at given times
//! interpolated within their range (plain CSV). Both look a time up in O(1).

use serde::{Deserialize, Serialize};

/// Hours in a TMY year (365 days, no 29 February).
pub const HOURS: usize = 8760;
/// Length of the periodic year, s.
pub const YEAR: f64 = HOURS as f64 * 3600.0;

/// The weather at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Direct normal irradiance, W/m².
    pub dni: f64,
    /// Diffuse horizontal irradiance, W/m².
    pub dhi: f64,
    /// Global horizontal irradiance, W/m².
    pub ghi: f64,
    /// Dry-bulb temperature, °C.
    pub t_amb: f64,
    /// Wind speed, m/s.
    pub wind_speed: f64,
    /// Wind direction, degrees clockwise from north, in [0, 360].
    pub wind_dir: f64,
}

/// The physical range of each quantity, in the order dni, dhi, ghi, t_amb,
/// wind_speed, wind_dir: (name, lowest, highest, unit). Irradiances lie below what
/// reaches the ground under a clear sky with cloud enhancement (the solar constant
/// is 1361 W/m2), temperatures within the records (-89 and 57 degC) with margin,
/// wind below the BpvThermal input's 100 m/s.
pub const BOUNDS: [(&str, f64, f64, &str); 6] = [
    ("dni", 0.0, 1500.0, "W/m2"),
    ("dhi", 0.0, 1200.0, "W/m2"),
    ("ghi", 0.0, 1600.0, "W/m2"),
    ("t_amb", -90.0, 70.0, "degC"),
    ("wind_speed", 0.0, 100.0, "m/s"),
    ("wind_dir", 0.0, 360.0, "deg"),
];

/// How far the diffuse irradiance may exceed the global, W/m2 plus a fraction of
/// the global: the diffuse part of the global irradiance cannot exceed it, beyond
/// measurement and rounding error.
pub const DHI_OVER_GHI: (f64, f64) = (25.0, 0.1);

/// Why `x`, the value of quantity `i` of [`BOUNDS`], is impossible, if it is.
pub fn out_of_bounds(i: usize, x: f64) -> Option<String> {
    let (_, lo, hi, unit) = BOUNDS[i];
    (!(lo..=hi).contains(&x))
        .then(|| format!("{x} {unit} lies outside the physical range [{lo}, {hi}] {unit}"))
}

/// Why diffuse `dhi` with global `ghi` is impossible, if it is.
pub fn dhi_exceeds_ghi(dhi: f64, ghi: f64) -> Option<String> {
    let limit = ghi + DHI_OVER_GHI.0 + DHI_OVER_GHI.1 * ghi;
    (dhi > limit).then(|| {
        format!("dhi = {dhi} W/m2 exceeds ghi = {ghi} W/m2: the diffuse part of the global irradiance cannot exceed it")
    })
}

impl Sample {
    /// The values in the order of [`BOUNDS`].
    pub fn values(&self) -> [f64; 6] {
        [
            self.dni,
            self.dhi,
            self.ghi,
            self.t_amb,
            self.wind_speed,
            self.wind_dir,
        ]
    }

    /// The first value outside its physical range (NaN is outside), or a diffuse
    /// irradiance beyond the global, if any.
    pub fn problem(&self) -> Option<String> {
        let v = self.values();
        (0..6)
            .find_map(|i| out_of_bounds(i, v[i]).map(|p| format!("{}: {p}", BOUNDS[i].0)))
            .or_else(|| dhi_exceeds_ghi(self.dhi, self.ghi))
    }

    /// Linear interpolation from `a` (w = 0) to `b` (w = 1); w = 0 gives `a` exactly.
    /// The wind direction goes the short way round the circle (see [`lerp_angle`]).
    pub fn lerp(a: &Self, b: &Self, w: f64) -> Self {
        let l = |x: f64, y: f64| x + w * (y - x);
        Self {
            dni: l(a.dni, b.dni),
            dhi: l(a.dhi, b.dhi),
            ghi: l(a.ghi, b.ghi),
            t_amb: l(a.t_amb, b.t_amb),
            wind_speed: l(a.wind_speed, b.wind_speed),
            wind_dir: lerp_angle(a.wind_dir, b.wind_dir, w),
        }
    }
}

/// Interpolate between two directions in degrees along the shorter arc (from 350° to
/// 10° through 0°, not back through 180°), at constant angular rate; exactly opposite
/// directions turn clockwise. The result lies in [0, 360]: w = 0 gives `a` unchanged
/// (so 360 stays 360, as EPW writes north), and only a value that crosses north is
/// wrapped, so north itself reads 360 when reached clockwise and 0 counterclockwise.
///
/// Interpolating the angle itself would swing a wind that veers through north by
/// almost a full turn; interpolating the unit vector would not keep w = 0 exact.
pub fn lerp_angle(a: f64, b: f64, w: f64) -> f64 {
    let d = rem_euclid(b - a + 180.0, 360.0) - 180.0;
    // rem_euclid gives [0, 360), so d ∈ [−180, 180); −180 means opposite: go clockwise.
    let d = if d == -180.0 { 180.0 } else { d };
    let x = a + w * d;
    if (0.0..=360.0).contains(&x) {
        x
    } else {
        x.rem_euclid(360.0)
    }
}

/// `x.rem_euclid(m)` for m > 0, without its `fmod` call where x already lies in
/// [0, m): there `fmod` returns x itself (it is exact), so this is the same value, bit
/// for bit (−0 included). The weather is read once per communication step, mostly at
/// times within the first year and directions less than 180° apart.
#[inline]
fn rem_euclid(x: f64, m: f64) -> f64 {
    if (0.0..m).contains(&x) {
        x
    } else {
        x.rem_euclid(m)
    }
}

/// The rows and how to look a time up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Series {
    /// 8760 hour-ending averages; row k (0-based) sits at (k + 0.5)·3600 s, periodic.
    Hourly(Vec<Sample>),
    /// Rows at strictly increasing times (plain CSV), linear within their range.
    Table(Table),
}

/// Rows at strictly increasing times with a bucket index for O(1) look-up. Only the
/// times and rows are serialized; deserializing checks them and rebuilds the index.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TableData")]
pub struct Table {
    times: Vec<f64>,
    rows: Vec<Sample>,
    /// `first[b]`: the last row at or before the start of bucket b; the buckets split
    /// [t_0, t_last] into `rows − 1` equal parts, so evenly spaced rows (the usual
    /// case) need no search, and uneven ones a binary search between the bucket's
    /// bounds.
    #[serde(skip_serializing)]
    first: Vec<usize>,
    #[serde(skip_serializing)]
    inv_width: f64,
}

/// A [`Table`] as deserialized, before [`Table::try_from`] checks it.
#[derive(Deserialize)]
struct TableData {
    times: Vec<f64>,
    rows: Vec<Sample>,
}

impl TryFrom<TableData> for Table {
    type Error = String;

    fn try_from(d: TableData) -> Result<Self, String> {
        let n = d.times.len();
        if n < 2 || d.rows.len() != n {
            return Err(format!(
                "weather table: {n} times and {} rows, at least 2 of each and as many rows \
                 as times are needed",
                d.rows.len()
            ));
        }
        for (k, w) in d.times.windows(2).enumerate() {
            if !(w[0].is_finite() && w[1].is_finite() && w[0] < w[1]) {
                return Err(format!(
                    "weather table: times {} and {} (rows {} and {}) are not finite and increasing",
                    w[0],
                    w[1],
                    k + 1,
                    k + 2
                ));
            }
        }
        for (k, r) in d.rows.iter().enumerate() {
            if let Some(p) = r.problem() {
                return Err(format!("weather table row {}: {p}", k + 1));
            }
        }
        Ok(Self::new(d.times, d.rows))
    }
}

impl Table {
    /// A table of `rows` at `times`; the caller guarantees at least two rows, finite,
    /// strictly increasing times (the reader checks and reports them).
    pub fn new(times: Vec<f64>, rows: Vec<Sample>) -> Self {
        let n = times.len();
        let (t0, t1) = (times[0], times[n - 1]);
        let buckets = n - 1;
        let width = (t1 - t0) / buckets as f64;
        let mut first = Vec::with_capacity(buckets + 1);
        let mut i = 0;
        for b in 0..=buckets {
            let start = t0 + b as f64 * width;
            while i + 1 < n && times[i + 1] <= start {
                i += 1;
            }
            first.push(i);
        }
        Self {
            times,
            rows,
            first,
            inv_width: 1.0 / width,
        }
    }

    /// A table as a crafted state could hold it, for the tests of deserialization.
    #[cfg(test)]
    pub(crate) fn new_unchecked(times: Vec<f64>, rows: Vec<Sample>) -> Self {
        Self {
            times,
            rows,
            first: Vec::new(),
            inv_width: 0.0,
        }
    }

    /// First and last time, s.
    pub fn range(&self) -> (f64, f64) {
        (self.times[0], self.times[self.times.len() - 1])
    }

    /// The rows.
    pub fn rows(&self) -> &[Sample] {
        &self.rows
    }

    /// The rows' times, s.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The interpolated sample at `t`, which must lie in [`Table::range`].
    fn at(&self, t: f64) -> Sample {
        let n = self.times.len();
        let (t0, _) = self.range();
        let b = (((t - t0) * self.inv_width).max(0.0) as usize).min(n - 2);
        // The row at or before t lies between the bucket's first row and the next
        // bucket's (widened by one for round-off in the bucket arithmetic): a binary
        // search there, so one outlying time costs O(log n), never a walk over rows.
        let lo = self.first[b].saturating_sub(1);
        let hi = (self.first[b + 1] + 2).min(n);
        let mut i = lo + self.times[lo..hi].partition_point(|&x| x <= t);
        i = i.saturating_sub(1);
        // Round-off beyond the widened bounds (never seen): a search over all rows.
        if self.times[i] > t || (i + 1 < n && self.times[i + 1] <= t) {
            i = self.times.partition_point(|&x| x <= t).saturating_sub(1);
        }
        if i + 1 == n {
            return self.rows[i];
        }
        let (ta, tb) = (self.times[i], self.times[i + 1]);
        Sample::lerp(&self.rows[i], &self.rows[i + 1], (t - ta) / (tb - ta))
    }
}

/// Why [`Series::at`] has no value.
#[derive(Clone, Debug, PartialEq)]
pub enum OutOfRange {
    /// The time is NaN or infinite.
    NotFinite(f64),
    /// Outside a table's [first, last] time.
    Outside {
        /// The time asked for, s.
        t: f64,
        /// The table's first and last time, s.
        range: (f64, f64),
    },
}

impl Series {
    /// The interpolated sample at time `t` (s since 1 January 00:00 local standard
    /// time).
    ///
    /// Hourly: periodic, `t` taken modulo the 8760-hour year. Table: `t` within the
    /// first and last time; a time beyond them by no more than 1e-9 of the range's
    /// magnitude (round-off of a master's time arithmetic) reads as the end row.
    pub fn at(&self, t: f64) -> Result<Sample, OutOfRange> {
        if !t.is_finite() {
            return Err(OutOfRange::NotFinite(t));
        }
        match self {
            Self::Hourly(rows) => Ok(hourly_at(rows, t)),
            Self::Table(table) => {
                let (t0, t1) = table.range();
                let tol = 1e-9 * t0.abs().max(t1.abs()).max(1.0);
                if t < t0 - tol || t > t1 + tol {
                    return Err(OutOfRange::Outside { t, range: (t0, t1) });
                }
                Ok(table.at(t.clamp(t0, t1)))
            }
        }
    }
}

/// Periodic midpoint interpolation over [`HOURS`] rows.
fn hourly_at(rows: &[Sample], t: f64) -> Sample {
    let n = rows.len();
    // Row k's midpoint is (k + 0.5) h: u is the position in rows, w the fraction past
    // row i. Midpoints are multiples of 1800 s, so there u is integral and w = 0
    // exactly.
    let u = rem_euclid(t, YEAR) / 3600.0 - 0.5;
    let (i, w) = if u < 0.0 {
        // Before the first midpoint: between the last row and the first.
        (n - 1, u + 1.0)
    } else {
        // floor(u) for 0 ≤ u ≤ 8760 by truncation (exact there, and u is not −0: a
        // difference x − 0.5 that is zero is +0), without floor's libm call.
        let k = u as usize;
        let f = k as f64;
        // rem_euclid may round up to YEAR itself: u = 8759.5, the same place.
        (k.min(n - 1), u - f)
    };
    let j = if i + 1 == n { 0 } else { i + 1 };
    Sample::lerp(&rows[i], &rows[j], w)
}

/// The longest run of values flagged by `missing` in a periodic column (a run may
/// wrap from the end to the start): its first index and length, `None` if no value
/// is missing.
pub fn longest_gap(values: &[f64], missing: impl Fn(f64) -> bool) -> Option<(usize, usize)> {
    let n = values.len();
    let Some(valid) = values.iter().position(|&x| !missing(x)) else {
        return (n > 0).then_some((0, n));
    };
    // Walk once round the circle, starting just after a valid value.
    let mut best: Option<(usize, usize)> = None;
    let mut run = 0;
    for s in 1..=n {
        let i = (valid + s) % n;
        if missing(values[i]) {
            run += 1;
            if best.is_none_or(|(_, len)| run > len) {
                best = Some(((i + n + 1 - run) % n, run));
            }
        } else {
            run = 0;
        }
    }
    best
}

/// Fill the values flagged by `missing` in a periodic column by linear interpolation
/// between the nearest valid neighbours (wrapping round the year), along the shorter
/// arc for an `angle` in degrees. Returns how many were filled, or `None` if no value
/// is valid.
pub fn fill_missing(
    values: &mut [f64],
    missing: impl Fn(f64) -> bool,
    angle: bool,
) -> Option<usize> {
    let n = values.len();
    let valid: Vec<usize> = (0..n).filter(|&i| !missing(values[i])).collect();
    if valid.is_empty() {
        return None;
    }
    let filled = n - valid.len();
    if filled == 0 {
        return Some(0);
    }
    // Each gap lies after one valid index and before the next (cyclically).
    for (m, &a) in valid.iter().enumerate() {
        let b = valid[(m + 1) % valid.len()];
        let gap = (b + n - a) % n; // distance to the next valid one; n if only one
        let gap = if gap == 0 { n } else { gap };
        let (va, vb) = (values[a], values[b]);
        for s in 1..gap {
            let w = s as f64 / gap as f64;
            values[(a + s) % n] = if angle {
                lerp_angle(va, vb, w)
            } else {
                va + w * (vb - va)
            };
        }
    }
    Some(filled)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(x: f64) -> Sample {
        Sample {
            dni: x,
            dhi: 2.0 * x,
            ghi: 3.0 * x,
            t_amb: x - 10.0,
            wind_speed: 0.5 * x,
            wind_dir: (10.0 * x) % 360.0,
        }
    }

    #[test]
    fn rem_euclid_without_fmod_is_the_same_bits() {
        let below = |x: f64| f64::from_bits(x.to_bits() - 1);
        let mut xs = vec![0.0, -0.0, 1e-300, -1e-300, 0.5, 179.9, 180.0, 359.0];
        for m in [360.0, YEAR] {
            xs.extend([
                m,
                below(m),
                -m,
                below(-m),
                2.0 * m,
                -2.5 * m,
                m / 3.0,
                1e9 + 0.25,
            ]);
        }
        // A year of whole seconds and then some, and every direction difference.
        xs.extend((0..40_000).map(|k| f64::from(k) * 800.0 - 1e6));
        xs.extend((0..72_000).map(|k| f64::from(k) * 0.01 - 180.0));
        for m in [360.0, YEAR] {
            for &x in &xs {
                let (fast, libm) = (rem_euclid(x, m), x.rem_euclid(m));
                assert_eq!(
                    fast.to_bits(),
                    libm.to_bits(),
                    "{x} mod {m}: {fast} vs {libm}"
                );
            }
        }
    }

    #[test]
    fn angles_take_the_short_way() {
        // Reaching north exactly: 360 turning clockwise, 0 the other way (both north).
        assert_eq!(lerp_angle(350.0, 10.0, 0.5), 360.0);
        assert_eq!(lerp_angle(10.0, 350.0, 0.5), 0.0);
        assert_eq!(lerp_angle(350.0, 10.0, 0.75), 5.0);
        assert_eq!(lerp_angle(350.0, 10.0, 0.25), 355.0);
        assert_eq!(lerp_angle(10.0, 350.0, 0.75), 355.0);
        assert_eq!(lerp_angle(10.0, 350.0, 0.25), 5.0);
        assert_eq!(lerp_angle(90.0, 180.0, 0.5), 135.0);
        // Opposite: clockwise either way round.
        assert_eq!(lerp_angle(0.0, 180.0, 0.5), 90.0);
        assert_eq!(lerp_angle(180.0, 0.0, 0.5), 270.0);
        // w = 0 keeps the value as given, 360 included.
        assert_eq!(lerp_angle(360.0, 20.0, 0.0), 360.0);
        assert_eq!(lerp_angle(360.0, 20.0, 0.5), 10.0);
        for (a, b) in [(0.0, 359.0), (359.0, 0.0), (123.0, 303.0), (360.0, 0.0)] {
            for k in 0..=20 {
                let x = lerp_angle(a, b, f64::from(k) / 20.0);
                assert!((0.0..=360.0).contains(&x), "{a} {b} {k}: {x}");
            }
        }
    }

    #[test]
    fn hourly_midpoints_are_the_rows_and_between_is_linear() {
        let rows: Vec<Sample> = (0..HOURS).map(|k| row((k % 97) as f64)).collect();
        let s = Series::Hourly(rows.clone());
        for k in [0, 1, 500, 4321, HOURS - 1] {
            assert_eq!(s.at((k as f64 + 0.5) * 3600.0).unwrap(), rows[k]);
            // A quarter of the way to the next midpoint.
            let got = s.at((k as f64 + 0.75) * 3600.0).unwrap();
            let next = rows[(k + 1) % HOURS];
            let want = rows[k].dni + 0.25 * (next.dni - rows[k].dni);
            assert!((got.dni - want).abs() < 1e-12, "{k}: {} vs {want}", got.dni);
        }
        // Periodic: t = 0 lies halfway between the last row and the first.
        let (last, first) = (rows[HOURS - 1], rows[0]);
        let at0 = s.at(0.0).unwrap();
        assert!((at0.t_amb - 0.5 * (last.t_amb + first.t_amb)).abs() < 1e-12);
        // Years repeat, before and after.
        for t in [0.0, 1000.0, 1800.0, 7.25e6] {
            let a = s.at(t).unwrap();
            for y in [-1.0, 1.0, 3.0] {
                let b = s.at(t + y * YEAR).unwrap();
                assert!((a.dni - b.dni).abs() < 1e-9, "{t} + {y} years");
            }
        }
    }

    #[test]
    fn hourly_lookup_is_the_floor_formula_bit_for_bit() {
        // The lookup as it was written with floor and rem_euclid, against the one used,
        // at every 7th second of a year and a half and at the midpoints' neighbours.
        let reference = |rows: &[Sample], t: f64| {
            let n = rows.len();
            let u = t.rem_euclid(YEAR) / 3600.0 - 0.5;
            let (i, w) = if u < 0.0 {
                (n - 1, u + 1.0)
            } else {
                let f = u.floor();
                ((f as usize).min(n - 1), u - f)
            };
            Sample::lerp(&rows[i], &rows[if i + 1 == n { 0 } else { i + 1 }], w)
        };
        let rows: Vec<Sample> = (0..HOURS)
            .map(|k| Sample {
                wind_dir: (k * 37 % 360) as f64,
                ..row(((k * 7919) % 1013) as f64 / 3.0)
            })
            .collect();
        let below = |x: f64| f64::from_bits(x.to_bits() - 1);
        let mut ts: Vec<f64> = (0..(3 * 86_400 * 365 / 2 / 7))
            .map(|k| (7 * k) as f64)
            .collect();
        for k in 0..HOURS {
            let m = (k as f64 + 0.5) * 3600.0;
            ts.extend([m, below(m), m + 0.25, m - 1e-7]);
        }
        ts.extend([-0.0, -1.0, YEAR, below(YEAR), -YEAR - 0.5, 3.0 * YEAR + 1.0]);
        for t in ts {
            let (got, want) = (hourly_at(&rows, t), reference(&rows, t));
            for (a, b) in [
                (got.dni, want.dni),
                (got.dhi, want.dhi),
                (got.ghi, want.ghi),
                (got.t_amb, want.t_amb),
                (got.wind_speed, want.wind_speed),
                (got.wind_dir, want.wind_dir),
            ] {
                assert_eq!(a.to_bits(), b.to_bits(), "t = {t}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn non_finite_time_is_refused() {
        let s = Series::Hourly(vec![row(1.0); HOURS]);
        assert!(matches!(s.at(f64::NAN), Err(OutOfRange::NotFinite(_))));
        assert!(matches!(s.at(f64::INFINITY), Err(OutOfRange::NotFinite(_))));
    }

    #[test]
    fn table_is_linear_within_and_refuses_outside() {
        // Uneven spacing exercises the bucket search.
        let times = vec![0.0, 1.0, 1.5, 10.0, 10.25, 100.0];
        let rows: Vec<Sample> = (0..times.len()).map(|k| row(k as f64 * 7.0)).collect();
        let s = Series::Table(Table::new(times.clone(), rows.clone()));
        for (t, r) in times.iter().zip(&rows) {
            assert_eq!(s.at(*t).unwrap(), *r);
        }
        for t in [0.3, 1.2, 5.0, 10.1, 50.0, 99.9] {
            let i = times.iter().rposition(|&x| x <= t).unwrap();
            let w = (t - times[i]) / (times[i + 1] - times[i]);
            let want = rows[i].ghi + w * (rows[i + 1].ghi - rows[i].ghi);
            assert!((s.at(t).unwrap().ghi - want).abs() < 1e-12, "{t}");
        }
        assert_eq!(
            s.at(-0.5),
            Err(OutOfRange::Outside {
                t: -0.5,
                range: (0.0, 100.0)
            })
        );
        assert!(s.at(100.001).is_err());
        // Round-off at the end reads as the end.
        assert_eq!(s.at(100.0 + 1e-12).unwrap(), rows[5]);
    }

    #[test]
    fn gaps_fill_linearly_and_wrap() {
        let m = -9900.0;
        let mut v = vec![m, 1.0, m, m, 4.0, 5.0, m];
        let n = fill_missing(&mut v, |x| x <= -9900.0, false).unwrap();
        assert_eq!(n, 4);
        // 1 → 4 over three steps; the wrap gap from 5 (index 5) to 1 (index 1) spans
        // indices 6 and 0: 5 + (1 − 5)/3, 5 + 2(1 − 5)/3.
        let want = [5.0 - 8.0 / 3.0, 1.0, 2.0, 3.0, 4.0, 5.0, 5.0 - 4.0 / 3.0];
        for (g, w) in v.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{v:?}");
        }
        let mut one = vec![m, 7.0, m];
        assert_eq!(fill_missing(&mut one, |x| x <= -9900.0, false), Some(2));
        assert_eq!(one, vec![7.0; 3]);
        let mut none = vec![m; 3];
        assert_eq!(fill_missing(&mut none, |x| x <= -9900.0, false), None);
        let mut dirs = vec![350.0, 999.0, 10.0];
        assert_eq!(fill_missing(&mut dirs, |x| x >= 999.0, true), Some(1));
        assert_eq!(dirs[1], 360.0);
    }
}
