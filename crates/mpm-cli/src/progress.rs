//! Progress display: a bar with ETA on a terminal, a plain line every 10 %
//! otherwise (logs, CI). Once the run's first steps have taken
//! [`TIMED_S`], the time left is extrapolated from them, and a run that
//! would take more than an hour is warned about as `mpm check` warns
//! ([`mpm_io::cost::estimate::long_run_warning`]; issue 34 item 11: a
//! `Fixed(1e-12)` step started a run of 2e11 steps without a word).

use std::io::IsTerminal;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use mpm_io::Progress;

/// The wall time of the first steps the run's length is extrapolated from.
pub const TIMED_S: f64 = 2.0;

pub struct Bar {
    bar: Option<ProgressBar>,
    /// The next tenth of the end time a plain line is due at (1..=10).
    next_tenth: u32,
    /// When and at what simulated time the first step was reported.
    first: Option<(Instant, f64)>,
    /// Whether the run's length has been extrapolated.
    timed: bool,
}

/// Ticks of the bar over the run's end time.
const TICKS: u64 = 1000;

impl Bar {
    /// A bar over simulated time: with an adaptive step the count of steps
    /// is known only at the end (`steps`, from the first step, is shown as
    /// an estimate), so the fraction done is `t / t_end`.
    pub fn new(steps: u64) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(TICKS);
            b.set_style(
                ProgressStyle::with_template("{bar:40} {percent:>3} %  {msg}  ETA {eta}")
                    .expect("a valid template"),
            );
            b.set_message(format!("step 0 (about {steps})"));
            b
        });
        Bar {
            bar,
            next_tenth: 1,
            first: None,
            timed: false,
        }
    }

    /// After [`TIMED_S`] of steps, the warning of a run longer than an
    /// hour, once.
    fn time_the_start(&mut self, p: Progress) {
        let Some((t0, time0)) = self.first else {
            self.first = Some((Instant::now(), p.time));
            return;
        };
        let elapsed = t0.elapsed().as_secs_f64();
        if self.timed || elapsed < TIMED_S || p.time <= time0 {
            return;
        }
        self.timed = true;
        let left = elapsed * (p.t_end - p.time) / (p.time - time0);
        if let Some(w) =
            mpm_io::cost::estimate::long_run_warning(left, rayon::current_num_threads())
        {
            let line = format!("warning: {w} (from its first {elapsed:.1} s of steps)");
            match &self.bar {
                Some(b) => b.println(line),
                None => eprintln!("{line}"),
            }
        }
    }

    pub fn update(&mut self, p: Progress) {
        self.time_the_start(p);
        let done = if p.t_end > 0.0 {
            (p.time / p.t_end).clamp(0.0, 1.0)
        } else {
            1.0
        };
        match &self.bar {
            Some(b) => {
                b.set_position((done * TICKS as f64) as u64);
                if p.step.is_multiple_of(50) {
                    b.set_message(format!(
                        "t = {:.4} / {:.4} s, step {}",
                        p.time, p.t_end, p.step
                    ));
                }
            }
            None => {
                if self.next_tenth <= 10 && done >= self.next_tenth as f64 / 10.0 - 1e-12 {
                    eprintln!(
                        "t = {:.4} / {:.4} s ({:.0} %), step {}",
                        p.time,
                        p.t_end,
                        100.0 * done,
                        p.step
                    );
                    while self.next_tenth <= 10 && done >= self.next_tenth as f64 / 10.0 - 1e-12 {
                        self.next_tenth += 1;
                    }
                }
            }
        }
    }

    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
