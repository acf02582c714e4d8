//! Layout of the rotor state `s = (u, u', v, v', phi, phi')`.
//!
//! `u = x/eps`, `v = y/eps` locate the disk's geometric centre `B`; `phi` is the rotation
//! angle, the centre of mass sitting at `B + eps (cos phi, sin phi)`. Contact laws with
//! degrees of freedom of their own append them after these six.

/// Index of `u = x/eps`.
pub const U: usize = 0;
/// Index of `u'`.
pub const DU: usize = 1;
/// Index of `v = y/eps`.
pub const V: usize = 2;
/// Index of `v'`.
pub const DV: usize = 3;
/// Index of the rotation angle `phi`.
pub const PHI: usize = 4;
/// Index of the speed `phi'`.
pub const DPHI: usize = 5;
/// Number of rotor states.
pub const ROTOR_DIM: usize = 6;
/// Largest state dimension the model supports (rotor plus contact-law states).
pub const MAX_DIM: usize = 16;
/// Names of the rotor states, in order.
pub const NAMES: [&str; ROTOR_DIM] = ["u", "du", "v", "dv", "phi", "dphi"];

/// Runs `f` on a stack scratch of `n` copies of `fill`, the array sized to the state: six
/// entries for the rotor alone, eight, or [`MAX_DIM`]. Filling `MAX_DIM` dual numbers
/// per evaluation of the field was a tenth of the tangent run's time.
#[inline(always)]
pub(crate) fn with_scratch<R: Copy, T>(n: usize, fill: R, f: impl FnOnce(&mut [R]) -> T) -> T {
    if n <= ROTOR_DIM {
        f(&mut [fill; ROTOR_DIM][..n])
    } else if n <= 8 {
        f(&mut [fill; 8][..n])
    } else {
        f(&mut [fill; MAX_DIM][..n])
    }
}
