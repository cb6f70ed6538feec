//! Progress display: a bar with ETA on a terminal, a plain line every 10 %
//! otherwise (logs, CI).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};
use mpm_io::Progress;

pub struct Bar {
    bar: Option<ProgressBar>,
    steps: u64,
    next_line: u64,
}

impl Bar {
    pub fn new(steps: u64) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(steps);
            b.set_style(
                ProgressStyle::with_template("{bar:40} {pos}/{len} steps  {msg}  ETA {eta}")
                    .expect("a valid template"),
            );
            b
        });
        Bar {
            bar,
            steps,
            next_line: steps.div_ceil(10),
        }
    }

    pub fn update(&mut self, p: Progress) {
        match &self.bar {
            Some(b) => {
                b.set_position(p.step);
                if p.step % 50 == 0 {
                    b.set_message(format!("t = {:.4} / {:.4} s", p.time, p.t_end));
                }
            }
            None => {
                if p.step >= self.next_line {
                    eprintln!(
                        "step {}/{} ({:.0} %), t = {:.4} s",
                        p.step,
                        self.steps,
                        100.0 * p.step as f64 / self.steps.max(1) as f64,
                        p.time
                    );
                    self.next_line += self.steps.div_ceil(10);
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
