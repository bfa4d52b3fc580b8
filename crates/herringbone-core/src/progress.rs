//! How far a long stage loop is, for a front end that shows it.
//!
//! One mechanism for every stage: a loop calls [`tick`]`(stage, done, total)` (one
//! line, e.g. `progress::tick(progress::LTCA, k, n)`); a front end (the CLI's
//! progress bars on stderr) registers a [`Sink`] with [`set_sink`] and receives
//! the ticks. Without a sink a tick is one relaxed atomic load, so library users,
//! tests and the Python package pay nothing and see nothing.
//!
//! The sink is process-wide (a stage loop may run on a worker thread), and ticks
//! of one stage may come from several threads; `done` counts what is finished of
//! `total` (the sink keeps the largest `done` it saw). A stage that restarts (the
//! LTCA of each helical half, or of each pair of a contact-ratio study) starts
//! again from `done = 0`. Ticks never change a result.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::RwLock;

/// Receives `(stage, done, total)` from every [`tick`].
pub type Sink = Box<dyn Fn(&str, u64, u64) + Send + Sync>;

/// Loaded tooth contact analysis: mesh positions of one helical half.
pub const LTCA: &str = "LTCA";
/// The impact stage's contact-ratio study: modified pairs done.
pub const IMPACT_STUDY: &str = "impact contact-ratio study";
/// Housing meshing by the external Gmsh process: the steps its log reports done
/// (1D, 2D, 3D, optimisation, and second order for Tet10).
pub const HOUSING_MESHING: &str = "housing meshing (Gmsh)";
/// Housing FE model: tetrahedra assembled into K and M.
pub const HOUSING_ASSEMBLY: &str = "housing assembly";
/// Shift-invert Lanczos: Lanczos vectors built, of the most the solve may take.
pub const EIGEN: &str = "eigen solve";
/// Forced response by modal superposition: modes integrated.
pub const RESPONSE: &str = "response";
/// A lumped-model run: kept samples recorded.
pub const LUMPED: &str = "lumped simulation";
/// The multibody start-up: milliseconds of simulated time.
pub const MULTIBODY: &str = "multibody";

/// What a stage counts, for the sink's display ("" for a stage it does not know).
pub fn unit(stage: &str) -> &'static str {
    match stage {
        LTCA => "mesh positions (per half)",
        IMPACT_STUDY => "pairs",
        HOUSING_MESHING => "Gmsh steps (1D, 2D, 3D, optimise, order 2)",
        HOUSING_ASSEMBLY => "elements",
        EIGEN => "Lanczos vectors (at most)",
        RESPONSE => "modes",
        LUMPED => "samples",
        MULTIBODY => "ms simulated",
        _ => "",
    }
}

static ON: AtomicBool = AtomicBool::new(false);
static SINK: RwLock<Option<Sink>> = RwLock::new(None);

/// Register `sink` (replacing any earlier one), or remove it with `None`.
pub fn set_sink(sink: Option<Sink>) {
    let on = sink.is_some();
    match SINK.write() {
        Ok(mut s) => *s = sink,
        Err(poisoned) => *poisoned.into_inner() = sink,
    }
    ON.store(on, Ordering::Release);
}

/// `done` of `total` of `stage` are finished (a no-op without a sink). A count
/// that is not a `u64` (negative) arrives as 0; a sink ignores `total = 0`.
#[inline]
pub fn tick(stage: &str, done: impl TryInto<u64>, total: impl TryInto<u64>) {
    if !ON.load(Ordering::Relaxed) {
        return;
    }
    let (done, total) = (done.try_into().unwrap_or(0), total.try_into().unwrap_or(0));
    if let Ok(s) = SINK.read() {
        if let Some(f) = s.as_ref() {
            f(stage, done, total);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    #[test]
    fn ticks_reach_the_sink_only_while_it_is_registered() {
        tick(LTCA, 1usize, 4usize); // no sink: nothing happens
        let seen = Arc::new(Mutex::new(Vec::new()));
        let s = Arc::clone(&seen);
        set_sink(Some(Box::new(move |st, d, t| {
            s.lock().unwrap().push((st.to_string(), d, t))
        })));
        tick(LTCA, 2usize, 4usize);
        std::thread::spawn(|| tick(EIGEN, 3u32, 9u32))
            .join()
            .unwrap();
        tick(RESPONSE, -1i64, 5i64); // not representable: 0, never a panic
        set_sink(None);
        tick(LTCA, 3usize, 4usize);
        let v = seen.lock().unwrap().clone();
        assert_eq!(
            v,
            vec![
                (LTCA.to_string(), 2, 4),
                (EIGEN.to_string(), 3, 9),
                (RESPONSE.to_string(), 0, 5)
            ]
        );
        assert_eq!(unit(LTCA), "mesh positions (per half)");
        assert_eq!(unit("anything else"), "");
    }
}
