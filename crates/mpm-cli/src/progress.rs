//! Progress display: a bar with ETA on a terminal, a plain line every 10 %
//! otherwise (logs, CI).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};
use mpm_io::Progress;

pub struct Bar {
    bar: Option<ProgressBar>,
    /// The next tenth of the end time a plain line is due at (1..=10).
    next_tenth: u32,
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
        Bar { bar, next_tenth: 1 }
    }

    pub fn update(&mut self, p: Progress) {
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
