//! The harmonic polynomials in vector lanes, once for every lane width: the AVX2 form
//! ([`super::spherical_harmonics_avx2`], four directions) and the AVX-512 one
//! ([`super::spherical_harmonics_avx512`], eight) evaluate the same expressions through
//! [`F64Lanes`]. The scalar [`super::spherical_harmonics::polynomials`] stays written out on its
//! own: it is the definition the vector forms are tested against, bit for bit.

use super::spherical_harmonics::COUNT;

/// A vector of f64 lanes and the IEEE operations the polynomials take, each rounded once,
/// lane by lane, as the scalar operation is.
///
/// # Safety
///
/// The methods may run only on a CPU with the instructions of the implementing type: callers
/// are `#[target_feature]` functions compiled for them.
pub(super) trait F64Lanes: Copy {
    /// Every lane `v`.
    unsafe fn splat(v: f64) -> Self;
    unsafe fn mul(self, b: Self) -> Self;
    unsafe fn add(self, b: Self) -> Self;
    unsafe fn sub(self, b: Self) -> Self;
}

/// [`super::spherical_harmonics::polynomials`] in lanes: each expression as written there,
/// operation for operation.
///
/// # Safety
///
/// As for [`F64Lanes`]: the CPU has `V`'s instructions.
#[inline(always)]
pub(super) unsafe fn polynomial_lanes<V: F64Lanes>(x: V, y: V, z: V) -> [V; COUNT] {
    let c = |v| unsafe { V::splat(v) };
    let (one, three, five, seven) = (c(1.0), c(3.0), c(5.0), c(7.0));
    let (thirty, thirty_five) = (c(30.0), c(35.0));
    let (x2, y2, z2) = (x.mul(x), y.mul(y), z.mul(z));
    let (xy, yz, xz) = (x.mul(y), y.mul(z), x.mul(z));
    let d = x2.sub(y2);
    let a = three.mul(x2).sub(y2);
    let b = x2.sub(three.mul(y2));
    let z5 = five.mul(z2);
    let z7 = seven.mul(z2);
    [
        // l = 1
        y,
        z,
        x,
        // l = 2
        xy,
        yz,
        three.mul(z2).sub(one),
        xz,
        d,
        // l = 3
        y.mul(a),
        xy.mul(z),
        y.mul(z5.sub(one)),
        z.mul(z5.sub(three)),
        x.mul(z5.sub(one)),
        z.mul(d),
        x.mul(b),
        // l = 4
        xy.mul(d),
        yz.mul(a),
        xy.mul(z7.sub(one)),
        yz.mul(z7.sub(three)),
        z2.mul(thirty_five.mul(z2).sub(thirty)).add(three),
        xz.mul(z7.sub(three)),
        d.mul(z7.sub(one)),
        xz.mul(b),
        x2.mul(b).sub(y2.mul(a)),
    ]
}
