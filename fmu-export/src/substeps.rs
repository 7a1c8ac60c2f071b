//! The substep grid shared by the models that integrate with a fixed internal step
//! (MODEL.md §6 for the plant, §12 for the thermal model).
//!
//! A communication step `[t, t + dt)` is cut into substeps that end on the grid
//! `startTime + k·h` (each point computed from k, never accumulated) and at `t + dt`:
//! a step that ends off the grid ends with one shorter substep, and the next step
//! finishes the interrupted grid interval. So the trajectory does not depend on how a
//! master cuts the run into communication steps whose ends lie on the grid.

/// Relative tolerance, in units of h, within which a time counts as a grid point
/// (round-off of a master's time arithmetic must not create sliver substeps).
pub const GRID_SNAP: f64 = 1e-6;

/// `floor(x)` as an integer without a libm call (baseline x86-64 has no rounding
/// instruction, and this runs on every step); saturates, NaN gives 0.
#[inline]
pub fn floor_i64(x: f64) -> i64 {
    let k = x as i64; // truncates toward zero
    if (k as f64) > x { k - 1 } else { k }
}

/// The grid `start + k·h` of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubstepGrid {
    start: f64,
    h: f64,
    /// 1/h, so that index estimates multiply rather than divide.
    inv_h: f64,
}

impl SubstepGrid {
    /// The grid of a run that starts at `start` with substep `h` (finite, > 0: the
    /// models validate it before any step).
    pub fn new(start: f64, h: f64) -> Self {
        Self {
            start,
            h,
            inv_h: 1.0 / h,
        }
    }

    /// Grid point k.
    #[inline]
    pub fn point(&self, k: i64) -> f64 {
        self.start + k as f64 * self.h
    }

    /// The grid point within the snap tolerance of `x`, if any.
    #[inline]
    fn near(&self, x: f64, tol: f64) -> Option<i64> {
        let k = floor_i64((x - self.start) * self.inv_h + 0.5);
        ((x - self.point(k)).abs() <= tol).then_some(k)
    }

    /// The substeps of the communication step `[t, t + dt]`: an iterator over their end
    /// times, starting from [`Substeps::current`].
    pub fn substeps(&self, t: f64, dt: f64) -> Substeps {
        let tol = GRID_SNAP * self.h + 8.0 * f64::EPSILON * (t + dt).abs().max(self.start.abs());
        let end = self.near(t + dt, tol).map_or(t + dt, |k| self.point(k));
        // cur, and k: the last grid point at or before cur.
        let (cur, k) = match self.near(t, tol) {
            Some(k) => (self.point(k), k),
            None => {
                let mut k = floor_i64((t - self.start) * self.inv_h);
                if self.point(k) > t {
                    k = k.saturating_sub(1);
                } else if self.point(k.saturating_add(1)) <= t {
                    k = k.saturating_add(1);
                }
                (t, k)
            }
        };
        Substeps {
            grid: *self,
            cur,
            end,
            k,
        }
    }
}

/// The end times of the substeps of one communication step (see
/// [`SubstepGrid::substeps`]).
#[derive(Clone, Debug)]
pub struct Substeps {
    grid: SubstepGrid,
    cur: f64,
    end: f64,
    /// The last grid point at or before `cur`.
    k: i64,
}

impl Substeps {
    /// Where the next substep starts: the step's start (snapped to the grid) before
    /// the first, the last substep's end after it.
    pub fn current(&self) -> f64 {
        self.cur
    }
}

impl Iterator for Substeps {
    type Item = f64;

    fn next(&mut self) -> Option<f64> {
        // Both finite: the models step only finite t and dt.
        if self.cur >= self.end {
            return None;
        }
        let next = self.grid.point(self.k.saturating_add(1));
        let mut t1 = if next <= self.end {
            self.k = self.k.saturating_add(1);
            next
        } else {
            self.end
        };
        if t1 <= self.cur {
            // h below the time's round-off: no grid progress possible.
            t1 = self.end;
        }
        self.cur = t1;
        Some(t1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ends(g: &SubstepGrid, t: f64, dt: f64) -> Vec<f64> {
        g.substeps(t, dt).collect()
    }

    #[test]
    fn floor_matches_libm() {
        for x in [
            -3.0,
            -2.5,
            -1.5,
            -1.0,
            -0.5,
            -0.0,
            0.0,
            0.3,
            0.5,
            1.0,
            2.999_999_999,
            1e12 + 0.5,
        ] {
            assert_eq!(floor_i64(x), x.floor() as i64, "{x}");
        }
        assert_eq!(floor_i64(f64::NAN), 0);
    }

    #[test]
    fn steps_on_the_grid_end_on_grid_points() {
        let g = SubstepGrid::new(28800.0, 0.1);
        let e = ends(&g, 28800.0, 1.0);
        assert_eq!(e.len(), 10);
        for (k, t1) in e.iter().enumerate() {
            assert_eq!(*t1, g.point(k as i64 + 1));
        }
    }

    #[test]
    fn an_off_grid_end_gives_one_shorter_substep_and_the_next_step_finishes_it() {
        let g = SubstepGrid::new(0.0, 0.1);
        assert_eq!(ends(&g, 0.0, 0.25), vec![0.1, 0.2, 0.25]);
        let mut s = g.substeps(0.25, 0.25);
        assert_eq!(s.current(), 0.25);
        assert_eq!(
            s.by_ref().collect::<Vec<_>>(),
            vec![g.point(3), g.point(4), g.point(5)]
        );
        assert_eq!(s.current(), g.point(5));
    }

    #[test]
    fn round_off_of_the_masters_time_snaps_to_the_grid() {
        let g = SubstepGrid::new(0.0, 0.1);
        let t = 0.1 + 0.2; // 0.30000000000000004
        let mut s = g.substeps(t, 0.1);
        assert_eq!(s.current(), g.point(3));
        assert_eq!(s.next(), Some(g.point(4)));
        assert_eq!(s.next(), None);
    }

    #[test]
    fn a_substep_below_the_times_round_off_still_ends_the_step() {
        let g = SubstepGrid::new(0.0, 1e-300);
        assert_eq!(ends(&g, 1e9, 1.0), vec![1e9 + 1.0]);
    }
}
