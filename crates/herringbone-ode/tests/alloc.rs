//! No allocation per step: a counting global allocator (this test binary's own)
//! shows that RK4 and DP54 — with dense-output sampling, and with switching
//! location — allocate nothing once their workspaces exist.

use herringbone_ode::bdf::{Bdf, BdfOptions};
use herringbone_ode::rk::{dp54_sampled, Dp54, Dp54Options, Rk4};
use herringbone_ode::{Integrator, OdeSystem, SampleGrid};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // const-initialised: reading it never allocates.
    static ALLOCS: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

/// Allocations made on this thread while `f` runs.
fn allocations(f: impl FnOnce()) -> u64 {
    let before = ALLOCS.with(|c| c.get());
    f();
    ALLOCS.with(|c| c.get()) - before
}

/// A chain of 12 masses with dead-zone springs between neighbours (24 states,
/// like the 12-DOF gear model), forced harmonically, with the 11 springs' gap
/// boundaries as switching functions and a forcing switch-on as time events.
struct DeadZoneChain;
const N: usize = 12;
const GAP: f64 = 0.05;

impl OdeSystem for DeadZoneChain {
    fn dim(&self) -> usize {
        2 * N
    }
    fn rhs(&mut self, t: f64, y: &[f64], d: &mut [f64]) {
        let (q, v) = y.split_at(N);
        d[..N].copy_from_slice(v);
        for i in 0..N {
            d[N + i] = -0.05 * v[i] - q[i];
        }
        for i in 0..N - 1 {
            let s = q[i + 1] - q[i];
            let f = if s > GAP {
                s - GAP
            } else if s < -GAP {
                s + GAP
            } else {
                0.0
            };
            d[N + i] += 4.0 * f;
            d[N + i + 1] -= 4.0 * f;
        }
        // Forcing on for the first half of every unit period.
        if t.fract() < 0.5 {
            d[N] += (3.0 * t).sin();
        }
    }
    fn switching_count(&self) -> usize {
        2 * (N - 1)
    }
    fn switching(&self, _t: f64, y: &[f64], g: &mut [f64]) -> usize {
        for i in 0..N - 1 {
            let s = y[i + 1] - y[i];
            g[2 * i] = s - GAP;
            g[2 * i + 1] = s + GAP;
        }
        2 * (N - 1)
    }
    fn next_time_event(&self, t: f64) -> f64 {
        let k = t.floor();
        [k + 0.5, k + 1.0, k + 1.5]
            .into_iter()
            .find(|&te| te > t)
            .unwrap()
    }
}

fn y0() -> Vec<f64> {
    (0..2 * N)
        .map(|i| 0.1 * ((i * 7 % 5) as f64 - 2.0))
        .collect()
}

#[test]
fn stepping_allocates_nothing_after_setup() {
    // The counter sees allocations (so a zero below means something).
    assert!(allocations(|| drop(std::hint::black_box(vec![1.0f64; 4]))) >= 1);
    for locate in [false, true] {
        // RK4: 20 000 steps with an observer.
        let mut sys = DeadZoneChain;
        let mut y = y0();
        let mut rk = Rk4::new(2 * N);
        rk.set_locate_switching(locate);
        let mut sum = 0.0;
        // First run sizes the switching workspace (setup).
        rk.integrate(&mut sys, 0.0, 1e-3, 10, &mut y, |_, _, _, _, _| {})
            .unwrap();
        let mut events = 0;
        let n = allocations(|| {
            let st = rk
                .integrate(&mut sys, 0.0, 1e-3, 20_000, &mut y, |_, _, _, y, d| {
                    sum += y[0] * d[N];
                })
                .unwrap();
            events = st.events;
        });
        assert_eq!(n, 0, "RK4 (locate {locate}) allocated {n} times");
        assert!(sum.is_finite());
        assert_eq!(events > 0, locate, "{events} events");

        // DP54 sampled at 20 000 dense-output points over 20 time units.
        let mut s = Dp54::new(
            2 * N,
            Dp54Options {
                rtol: 1e-8,
                atol: vec![1e-10],
                locate_switching: locate,
                ..Default::default()
            },
        )
        .unwrap();
        let y0 = y0();
        let mut acc = 0.0;
        let run = |s: &mut Dp54, acc: &mut f64| {
            dp54_sampled(
                s,
                &mut DeadZoneChain,
                0.0,
                &y0,
                20.0,
                (1..=20_000).map(|j| j as f64 * 1e-3),
                |_, _, y| *acc += y[3],
            )
            .unwrap()
        };
        run(&mut s, &mut acc);
        let mut st = Default::default();
        let n = allocations(|| st = run(&mut s, &mut acc));
        assert_eq!(n, 0, "DP54 (locate {locate}) allocated {n} times");
        assert!(st.accepted > 1000 && acc.is_finite(), "{st:?}");
        assert_eq!(st.events > 0, locate, "{st:?}");
    }
}

/// One run of `integrator` over 20 unit periods, 1000 samples each (the
/// first run sizes the buffers; the second is counted).
fn grid_run_allocations<I: Integrator>(integrator: &mut I) -> u64 {
    let grid = SampleGrid {
        period: 1.0,
        per_period: 1000,
        skip_periods: 2,
        periods: 18,
    };
    let y0 = y0();
    let mut acc = 0.0;
    let run = |i: &mut I, acc: &mut f64| {
        i.run_sampled(&mut DeadZoneChain, &y0, &grid, |_, _, _, y, d| {
            *acc += y[3] * d[3]
        })
        .unwrap()
    };
    run(integrator, &mut acc);
    let n = allocations(|| {
        let w = run(integrator, &mut acc);
        assert!(w.steps > 0 && w.rhs_evaluations > 0, "{w:?}");
    });
    assert!(acc.is_finite());
    n
}

#[test]
fn the_integrator_drivers_allocate_nothing_after_setup() {
    for locate in [false, true] {
        let mut rk = Rk4::new(2 * N).with_steps_per_period(2000);
        rk.set_locate_switching(locate);
        assert_eq!(grid_run_allocations(&mut rk), 0, "RK4 (locate {locate})");
        let mut dp = Dp54::new(
            2 * N,
            Dp54Options {
                rtol: 1e-8,
                atol: vec![1e-10],
                locate_switching: locate,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(grid_run_allocations(&mut dp), 0, "DP54 (locate {locate})");
    }
    let mut opts = BdfOptions::default();
    opts.step.rtol = 1e-6;
    opts.step.atol = vec![1e-9];
    let mut bdf = Bdf::new(2 * N, opts).unwrap();
    assert_eq!(grid_run_allocations(&mut bdf), 0, "BDF");
}
