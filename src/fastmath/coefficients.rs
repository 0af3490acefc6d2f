//! Polynomial coefficients of `sincos_2pi`, pasted from `tools/sincos_remez.py`'s output
//! (`tools/sincos_remez.out`) as the shortest decimals that round to the script's bit patterns
//! (the patterns are in the comments, and a test checks them), so they are exactly the values
//! the script bounded.
//!
//! With `t` in [-1/2, 1/2] and `z = t^2` in [0, 1/4]: in f64 `sin(pi/2 t) ~ t P(z)` with
//! `P(z) = S[0] + S[1] z + ...`; in f32 `sin(pi/2 t) ~ t + t K(z)` with `K(z) = S[0] +
//! S[1] z + ...`; in both `cos(pi/2 t) ~ C[0] + C[1] z + ...` with `C[0] = 1`.
//! Each set is a near-minimax fit (a Remez exchange; then the coefficients are rounded to the
//! format one at a time, lowest degree first, and the rest refitted after each rounding).

/// sin, f32, split form `sin(pi/2 t) ~ t + t K(z)`: `K ~ sin(pi/2 t)/t - 1`, degree 3 in z,
/// weight `t / sin(pi/2 t)`. Proven |t + t K - sin| / sin <= 1.02e-8.
pub(crate) const SIN_F32: [f32; 4] = [
    0.5707963,     // 0x3f121fb5
    -0.6459626,    // 0xbf255dce
    0.07967021,    // 0x3da32a23
    -0.0045744283, // 0xbb95e516
];

/// cos, f32: degree 4 in z (8 in t), relative weight. Proven |poly - cos| / cos <= 4.37e-10.
pub(crate) const COS_F32: [f32; 5] = [
    1.0,          // 0x3f800000
    -1.2337005,   // 0xbf9de9e6
    0.25366855,   // 0x3e81e0d8
    -0.020855596, // 0xbcaad95b
    0.0008944864, // 0x3a6a7bf7
];

/// sin, f64: degree 6 in z (13 in t), absolute weight. Proven |poly - sin| <= 2.18e-18.
pub(crate) const SIN_F64: [f64; 7] = [
    std::f64::consts::FRAC_PI_2, // 0x3ff921fb54442d18 (pi/2 rounded)
    -0.6459640975062377,         // 0xbfe4abbce625be06
    0.07969262624582422,         // 0x3fb466bc67754a63
    -0.00468175412923795,        // 0xbf732d2ccdf7c450
    0.0001604411294250558,       // 0x3f250782cec0b2a6
    -3.598573278027575e-6,       // 0xbece2fe094cfec5d
    5.625097835256446e-8,        // 0x3e6e33135a4bb10c
];

/// cos, f64: degree 6 in z (12 in t), relative weight. Proven |poly - cos| <= 6.14e-17.
pub(crate) const COS_F64: [f64; 7] = [
    1.0,                    // 0x3ff0000000000000
    -1.2337005501361553,    // 0xbff3bd3cc9be459d
    0.2536695078999563,     // 0x3fd03c1f081b0df1
    -0.020863480735806027,  // 0xbf955d3c7dc398e3
    0.0009192599536132273,  // 0x3f4e1f4fb7f92933
    -2.5200140960619902e-5, // 0xbefa6c9c801fee88
    4.6553067822477235e-7,  // 0x3e9f3dc1933ee33b
];
