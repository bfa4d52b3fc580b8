//! The bearing forces of every lane, accumulated across the lanes.
//!
//! Per lane this is [`BearingStats::push`] exactly: for each channel
//! F_b = Σ (k_b q + c_b q̇) over its terms (a term of k_b = c_b = 0 left out, as
//! the scalar sum skips it), then the running peak |F_b|, minimum, maximum, sum
//! and sum of squares, in the scalar order. Written across the lanes, so the
//! compiler vectorises it (one 4-wide operation per scalar one, the skipped term
//! a blend); the scalar push, which copied each lane's state out of the batch and
//! ran the channels one lane at a time, was a fifth of the batch's integration.
//!
//! Lanes whose channels differ in layout (another channel count or state index:
//! a floating pinion has no axial pinion bearing) keep the per-lane scalar push.

use super::excite::V;
use super::kernel::{add, mul};
use super::LANES;
use crate::bearing::{BearingStats, MAX_TERMS};

/// One channel of every lane.
#[derive(Debug, Clone)]
struct Channel {
    /// The terms every lane sums (position index, k_b, c_b); those of
    /// k_b = c_b = 0 are left out, which all lanes must agree on.
    terms: [(usize, V, V); MAX_TERMS],
    n_terms: usize,
    peak: V,
    min: V,
    max: V,
    sum: V,
    sum_sq: V,
}

/// The channels of every lane and the samples pushed.
#[derive(Debug, Clone)]
pub(crate) struct BearingLanes {
    channels: Vec<Channel>,
    dofs: usize,
    n: usize,
}

impl BearingLanes {
    /// From every lane's channels (unused lanes repeat a real one); `None` when
    /// a lane has none or their layouts differ (channels, state indices, or
    /// which terms are zero).
    pub(crate) fn new(stats: &[&BearingStats]) -> Option<Self> {
        let first = stats.first()?;
        if stats.len() != LANES || first.is_empty() {
            return None;
        }
        let on = |(_, k, c): &(usize, f64, f64)| *k != 0.0 || *c != 0.0;
        let same = stats.iter().all(|s| {
            s.dofs == first.dofs
                && s.n == 0
                && s.channels.len() == first.channels.len()
                && s.channels.iter().zip(&first.channels).all(|(a, b)| {
                    a.terms
                        .iter()
                        .zip(&b.terms)
                        .all(|(x, y)| x.0 == y.0 && on(x) == on(y))
                })
        });
        // The state has 12 positions and 12 velocities: every index must be inside.
        let inside = first.dofs == 12
            && first
                .channels
                .iter()
                .all(|c| c.terms.iter().all(|t| t.0 < first.dofs));
        if !same || !inside {
            return None;
        }
        let per_lane = |f: &dyn Fn(usize) -> f64| -> V { std::array::from_fn(f) };
        let channels = (0..first.channels.len())
            .map(|c| {
                let ch = |l: usize| &stats[l].channels[c];
                let mut terms = [(0, [0.0; LANES], [0.0; LANES]); MAX_TERMS];
                let mut n_terms = 0;
                for (t, term) in ch(0).terms.iter().enumerate() {
                    if on(term) {
                        terms[n_terms] = (
                            term.0,
                            per_lane(&|l| ch(l).terms[t].1),
                            per_lane(&|l| ch(l).terms[t].2),
                        );
                        n_terms += 1;
                    }
                }
                Channel {
                    terms,
                    n_terms,
                    peak: per_lane(&|l| ch(l).peak),
                    min: per_lane(&|l| ch(l).min),
                    max: per_lane(&|l| ch(l).max),
                    sum: per_lane(&|l| ch(l).sum),
                    sum_sq: per_lane(&|l| ch(l).sum_sq),
                }
            })
            .collect();
        Some(BearingLanes {
            channels,
            dofs: first.dofs,
            n: 0,
        })
    }

    /// Add the sample at state `y` of every lane.
    #[inline(always)]
    pub(crate) fn push(&mut self, y: &[V; 24]) {
        let (q, v) = y.split_at(self.dofs);
        for ch in &mut self.channels {
            let mut f = [0.0; LANES];
            for &(i, k, c) in ch.terms.iter().take(ch.n_terms) {
                if let (Some(qi), Some(vi)) = (q.get(i), v.get(i)) {
                    f = add(f, add(mul(k, *qi), mul(c, *vi)));
                }
            }
            for l in 0..LANES {
                ch.peak[l] = ch.peak[l].max(f[l].abs());
                ch.min[l] = ch.min[l].min(f[l]);
                ch.max[l] = ch.max[l].max(f[l]);
            }
            ch.sum = add(ch.sum, f);
            ch.sum_sq = add(ch.sum_sq, mul(f, f));
        }
        self.n += 1;
    }

    /// Lane `l`'s statistics into its record's channels.
    pub(crate) fn write(&self, l: usize, out: &mut BearingStats) {
        for (o, ch) in out.channels.iter_mut().zip(&self.channels) {
            o.peak = ch.peak[l];
            o.min = ch.min[l];
            o.max = ch.max[l];
            o.sum = ch.sum[l];
            o.sum_sq = ch.sum_sq[l];
        }
        out.n = self.n;
    }
}
