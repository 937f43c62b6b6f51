//! Regression losses, averaged over the samples, with their gradients.

use super::Real;

crate::rl::params::named_choices! {
    /// The loss between a prediction and its target.
    pub enum Loss {
        /// Huber with δ = 1 (PyTorch's `smooth_l1_loss`): `½d²` for `|d| < 1`, `|d| − ½` beyond,
        /// so large TD errors pull linearly instead of quadratically.
        Huber = "huber",
        /// `(q − y)²`.
        Mse = "mse",
    }
}

impl Loss {
    /// The loss of one sample with error `d = prediction − target`.
    pub fn value<T: Real>(self, d: T) -> T {
        let half = T::of_f64(0.5);
        match self {
            Loss::Mse => d * d,
            Loss::Huber => {
                if d.abs() < T::one() {
                    half * d * d
                } else {
                    d.abs() - half
                }
            }
        }
    }

    /// ∂value/∂prediction at error `d`.
    pub fn derivative<T: Real>(self, d: T) -> T {
        match self {
            Loss::Mse => T::of_f64(2.0) * d,
            Loss::Huber => {
                if d.abs() < T::one() {
                    d
                } else if d > T::zero() {
                    T::one()
                } else {
                    -T::one()
                }
            }
        }
    }

    /// The mean loss over the samples, with ∂(mean loss)/∂prediction written into `grad`.
    pub fn mean_with_grad<T: Real>(self, prediction: &[T], target: &[T], grad: &mut [T]) -> T {
        assert_eq!(prediction.len(), target.len());
        assert_eq!(prediction.len(), grad.len());
        let n = T::of_f64(prediction.len() as f64);
        let mut total = T::zero();
        for ((&p, &y), g) in prediction.iter().zip(target).zip(grad.iter_mut()) {
            let d = p - y;
            total += self.value(d);
            *g = self.derivative(d) / n;
        }
        total / n
    }
}
