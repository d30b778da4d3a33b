//! The signal processing of the FDI chain: Butterworth low-pass (bilinear transform, designed
//! here for any order) and the Simpson window average of the report.

use nalgebra::Complex;
use serde::{Deserialize, Serialize};

/// Digital Butterworth low-pass of order `n`, cut-off `fc` [Hz] at sampling `fs` [Hz]:
/// analog prototype poles, pre-warped cut-off, bilinear transform, unit gain at DC.
/// Returns (b, a) with a[0] = 1, like scipy.signal.butter.
pub fn butterworth(n: usize, fc: f64, fs: f64) -> (Vec<f64>, Vec<f64>) {
    let omega = 2.0 * fs * (std::f64::consts::PI * fc / fs).tan();
    let poles: Vec<Complex<f64>> = (1..=n)
        .map(|k| {
            let angle = std::f64::consts::PI * (2 * k + n - 1) as f64 / (2 * n) as f64;
            let s = Complex::from_polar(omega, angle);
            (2.0 * fs + s) / (2.0 * fs - s)
        })
        .collect();
    let expand = |roots: &[Complex<f64>]| -> Vec<f64> {
        let mut c = vec![Complex::new(1.0, 0.0)];
        for r in roots {
            let mut next = vec![Complex::new(0.0, 0.0); c.len() + 1];
            for (i, ci) in c.iter().enumerate() {
                next[i] += ci;
                next[i + 1] -= ci * r;
            }
            c = next;
        }
        c.into_iter().map(|x| x.re).collect()
    };
    let a = expand(&poles);
    let zeros = vec![Complex::new(-1.0, 0.0); n];
    let b_raw = expand(&zeros);
    let gain = a.iter().sum::<f64>() / b_raw.iter().sum::<f64>();
    (b_raw.iter().map(|x| x * gain).collect(), a)
}

/// A direct-form II transposed IIR filter.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Iir {
    b: Vec<f64>,
    a: Vec<f64>,
    state: Vec<f64>,
}

impl Iir {
    pub fn new(b: Vec<f64>, a: Vec<f64>) -> Iir {
        let state = vec![0.0; b.len().max(a.len())];
        Iir { b, a, state }
    }

    #[inline]
    pub fn filter(&mut self, x: f64) -> f64 {
        // Slices of one length, so that the loop's indexing needs no bounds checks.
        let n = self.b.len();
        let (b, a, state) = (&self.b[..n], &self.a[..n], &mut self.state[..n]);
        let y = b[0] * x + state[0];
        for i in 1..n {
            state[i - 1] = state[i] + b[i] * x - a[i] * y;
        }
        y
    }
}

/// The report's window metric: the last `n` samples (n odd) integrated by Simpson's rule and
/// divided by the window's time length.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct SimpsonWindow {
    samples: Vec<f64>,
    next: usize,
    filled: usize,
    /// Samples pushed so far: a sample's index in the whole sequence is its push's.
    pushed: u64,
    /// The window's samples summed by the parity of that index: the rule's weights 4 and 2
    /// alternate with it, so the sum is kept in O(1) per push.
    parity_sums: [f64; 2],
}

impl SimpsonWindow {
    pub fn new(n: usize) -> SimpsonWindow {
        SimpsonWindow { samples: vec![0.0; n.max(3) | 1], next: 0, filled: 0, pushed: 0, parity_sums: [0.0; 2] }
    }

    /// Add a sample; the average over the window (over what has arrived, until it is full).
    #[inline]
    pub fn push(&mut self, x: f64) -> f64 {
        let n = self.samples.len();
        let leaving = std::mem::replace(&mut self.samples[self.next], x);
        self.parity_sums[(self.pushed % 2) as usize] += x;
        if self.filled == n {
            self.parity_sums[((self.pushed - n as u64) % 2) as usize] -= leaving;
        }
        self.pushed += 1;
        self.next = if self.next + 1 == n { 0 } else { self.next + 1 };
        self.filled = (self.filled + 1).min(n);
        if self.next == 0 {
            // Once a window: the sums again from the samples, so that rounding cannot drift.
            // Slot j holds sample pushed − n + j.
            self.parity_sums = [0.0; 2];
            for (j, s) in self.samples.iter().enumerate() {
                self.parity_sums[((self.pushed - n as u64 + j as u64) % 2) as usize] += s;
            }
        }
        if self.filled < n {
            return 0.0;
        }
        // Weights 1, 4, 2, 4, ..., 2, 4, 1 from the oldest sample (index pushed − n, in slot
        // `next`) over n − 1 intervals of unit length. n is odd: the newest has the oldest's
        // parity, and the interior samples of the other parity are the 4s.
        let oldest = self.samples[self.next];
        let parity = ((self.pushed - n as u64) % 2) as usize;
        let twos = self.parity_sums[parity] - oldest - x;
        let fours = self.parity_sums[1 - parity];
        (oldest + x + 4.0 * fours + 2.0 * twos) / 3.0 / (n - 1) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn butterworth_matches_scipy_signal_butter_60_hz_at_500_hz() {
        // scipy.signal.butter(n, 60, fs=500), printed by scipy 1.17.
        let expected: [(&[f64], &[f64]); 4] = [
            (&[0.283630678876287, 0.283630678876287], &[1.0, -0.4327386422474259]),
            (&[0.09131490043583196, 0.18262980087166392, 0.09131490043583196], &[1.0, -0.9824057931083952, 0.34766539485172315]),
            (
                &[0.02863530017091789, 0.08590590051275367, 0.08590590051275367, 0.02863530017091789],
                &[1.0, -1.518908634662937, 0.9600369703570468, -0.21204593432676666],
            ),
            (
                &[0.00891445723946302, 0.03565782895785208, 0.05348674343677812, 0.03565782895785208, 0.00891445723946302],
                &[1.0, -2.0483951377645093, 1.8417858416781627, -0.7824401031209366, 0.13168071503869175],
            ),
        ];
        // The highest order the FMU takes (MAX_BW_ORDER), printed the same way.
        let eighth: (&[f64], &[f64]) = (
            &[
                8.218427107298559e-05,
                0.0006574741685838847,
                0.0023011595900435966,
                0.004602319180087193,
                0.005752898975108991,
                0.004602319180087193,
                0.0023011595900435966,
                0.0006574741685838847,
                8.218427107298559e-05,
            ],
            &[
                1.0,
                -4.143802958194565,
                8.073026010442971,
                -9.441837794626684,
                7.176589681590152,
                -3.60505532173209,
                1.163211749572623,
                -0.21961547662868183,
                0.018523282970960172,
            ],
        );
        let orders = expected.iter().enumerate().map(|(i, e)| (i + 1, e)).chain([(crate::MAX_BW_ORDER as usize, &eighth)]);
        for (order, (b, a)) in orders {
            let (bb, aa) = butterworth(order, 60.0, 500.0);
            assert_eq!((bb.len(), aa.len()), (order + 1, order + 1));
            for (x, y) in bb.iter().zip(b.iter()).chain(aa.iter().zip(a.iter())) {
                assert!((x - y).abs() < 1e-12, "order {order}: {x} vs {y}");
            }
        }
    }

    #[test]
    fn the_filter_passes_dc_and_the_window_averages_exactly_for_cubics() {
        let (b, a) = butterworth(2, 60.0, 500.0);
        let mut f = Iir::new(b, a);
        let y = (0..500).map(|_| f.filter(1.0)).last().unwrap();
        assert!((y - 1.0).abs() < 1e-12);
        let mut w = SimpsonWindow::new(21);
        let mut avg = 0.0;
        for k in 0..21 {
            let t = k as f64;
            avg = w.push(t * t * t);
        }
        // ∫₀²⁰ t³ dt / 20 = 20³ / 4.
        assert!((avg - 2000.0).abs() < 1e-9, "{avg}");
    }

    #[test]
    fn the_running_window_equals_simpsons_rule_on_the_last_samples() {
        // A residual-like sequence with a spike 1e6 times the rest: the sums kept per push
        // against the rule applied to the last n samples afresh. Within round-off of the spike
        // (1e-16 of 1e3) while it is in the window and until the sums are taken afresh (at most
        // n samples later), of the rest after.
        for n in [3, 5, 21] {
            let mut w = SimpsonWindow::new(n);
            let xs: Vec<f64> = (0..500).map(|k| if k == 137 { 1e3 } else { 1e-3 * ((k as f64) * 0.7).sin().abs() }).collect();
            for (k, &x) in xs.iter().enumerate() {
                let got = w.push(x);
                if k + 1 < n {
                    assert_eq!(got, 0.0);
                    continue;
                }
                let last = &xs[k + 1 - n..=k];
                let weight = |i: usize| match i {
                    0 => 1.0,
                    _ if i == n - 1 => 1.0,
                    _ if i % 2 == 1 => 4.0,
                    _ => 2.0,
                };
                let weighted: f64 = last.iter().enumerate().map(|(i, x)| x * weight(i)).sum();
                let expected = weighted / 3.0 / (n - 1) as f64;
                let scale = if k >= 137 && k < 137 + 2 * n { 1e3 } else { 1e-3 };
                assert!((got - expected).abs() < 1e-13 * scale, "n = {n}, sample {k}: {got} vs {expected}");
            }
        }
    }
}
