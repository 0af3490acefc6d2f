//! 4 x 4 affine transforms of scene files: pbrt-v4's `Translate`, `Scale`, `Rotate`, `LookAt`,
//! `Transform` and `ConcatTransform` (pbrt-v4 book, section 3.9, *Transformations*; file
//! format: <https://pbrt.org/fileformat-v4>), and Mitsuba 3's `to_world` children.

use crate::geometry::Vec3;

/// A 4 x 4 matrix acting on column vectors, `m[row][col]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// The entries, row-major.
    pub m: [[f64; 4]; 4],
}

impl Default for Transform {
    fn default() -> Transform {
        Transform::identity()
    }
}

impl Transform {
    /// The identity.
    pub fn identity() -> Transform {
        let mut m = [[0.0; 4]; 4];
        for (i, row) in m.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        Transform { m }
    }

    /// `p -> p + d`.
    pub fn translate(d: Vec3<f64>) -> Transform {
        let mut t = Transform::identity();
        for (i, &x) in d.iter().enumerate() {
            t.m[i][3] = x;
        }
        t
    }

    /// `p -> (sx px, sy py, sz pz)`.
    pub fn scale(s: Vec3<f64>) -> Transform {
        let mut t = Transform::identity();
        for (i, &x) in s.iter().enumerate() {
            t.m[i][i] = x;
        }
        t
    }

    /// A rotation by `degrees` about `axis` (normalized here): Rodrigues' formula, as pbrt-v4's
    /// `Rotate` (pbrt-v4 book, section 3.9.7, *Rotation about an arbitrary axis*). A zero axis
    /// gives the identity.
    pub fn rotate(degrees: f64, axis: Vec3<f64>) -> Transform {
        let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        if len == 0.0 || !len.is_finite() {
            return Transform::identity();
        }
        let [x, y, z] = [axis[0] / len, axis[1] / len, axis[2] / len];
        let (s, c) = degrees.to_radians().sin_cos();
        let t = 1.0 - c;
        let mut r = Transform::identity();
        r.m[0] = [x * x * t + c, x * y * t - z * s, x * z * t + y * s, 0.0];
        r.m[1] = [x * y * t + z * s, y * y * t + c, y * z * t - x * s, 0.0];
        r.m[2] = [x * z * t - y * s, y * z * t + x * s, z * z * t + c, 0.0];
        r
    }

    /// The 16 numbers of pbrt-v4's `Transform` / `ConcatTransform`, which list the matrix
    /// column by column (the parser transposes them: pbrt-v4, src/pbrt/parser.cpp).
    pub fn from_column_major(v: &[f64; 16]) -> Transform {
        let mut t = Transform::identity();
        for (col, chunk) in v.chunks(4).enumerate() {
            for (row, &x) in chunk.iter().enumerate() {
                t.m[row][col] = x;
            }
        }
        t
    }

    /// The camera-from-world matrix of pbrt-v4's `LookAt eye look up` (pbrt-v4 book, section
    /// 3.9.9, *The look-at transformation*); `None` when `up` is
    /// parallel to the view direction or the eye is the look point.
    pub fn look_at(eye: Vec3<f64>, look: Vec3<f64>, up: Vec3<f64>) -> Option<Transform> {
        let dir = normalized(sub(look, eye))?;
        let right = normalized(cross(normalized(up)?, dir))?;
        let new_up = cross(dir, right);
        let mut world_from_camera = Transform::identity();
        for i in 0..3 {
            world_from_camera.m[i] = [right[i], new_up[i], dir[i], eye[i]];
        }
        world_from_camera.inverse()
    }

    /// `self * other`: `other` applied first.
    pub fn then_local(&self, other: &Transform) -> Transform {
        let mut m = [[0.0; 4]; 4];
        for (i, row) in m.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = (0..4).map(|k| self.m[i][k] * other.m[k][j]).sum();
            }
        }
        Transform { m }
    }

    /// The image of a point.
    pub fn point(&self, p: Vec3<f64>) -> Vec3<f64> {
        let mut out = [0.0; 3];
        let mut w = self.m[3][3];
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.m[i][3] + (0..3).map(|k| self.m[i][k] * p[k]).sum::<f64>();
        }
        w += (0..3).map(|k| self.m[3][k] * p[k]).sum::<f64>();
        if w != 1.0 && w != 0.0 {
            out.iter_mut().for_each(|o| *o /= w);
        }
        out
    }

    /// The factor by which the transform scales lengths, when it scales them equally in
    /// every direction (the lengths of the columns of the linear part agree to 1e-9 relative
    /// and the matrix is affine); `None` otherwise.
    pub fn uniform_scale(&self) -> Option<f64> {
        if self.m[3] != [0.0, 0.0, 0.0, 1.0] {
            return None;
        }
        let col = |j: usize| (0..3).map(|i| self.m[i][j].powi(2)).sum::<f64>().sqrt();
        let (a, b, c) = (col(0), col(1), col(2));
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.max(y);
        (a > 0.0 && close(a, b) && close(a, c)).then_some(a)
    }

    /// The inverse by Gauss-Jordan elimination with partial pivoting; `None` when singular.
    pub fn inverse(&self) -> Option<Transform> {
        let mut a = self.m;
        let mut inv = Transform::identity().m;
        for col in 0..4 {
            let pivot = (col..4).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
            if a[pivot][col].abs() < 1e-300 {
                return None;
            }
            a.swap(col, pivot);
            inv.swap(col, pivot);
            let p = a[col][col];
            for j in 0..4 {
                a[col][j] /= p;
                inv[col][j] /= p;
            }
            for i in (0..4).filter(|&i| i != col) {
                let f = a[i][col];
                for j in 0..4 {
                    a[i][j] -= f * a[col][j];
                    inv[i][j] -= f * inv[col][j];
                }
            }
        }
        Some(Transform { m: inv })
    }
}

fn sub(a: Vec3<f64>, b: Vec3<f64>) -> Vec3<f64> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: Vec3<f64>, b: Vec3<f64>) -> Vec3<f64> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalized(a: Vec3<f64>) -> Option<Vec3<f64>> {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (n > 0.0 && n.is_finite()).then(|| [a[0] / n, a[1] / n, a[2] / n])
}

/// Euclidean distance between two points.
pub fn distance(a: Vec3<f64>, b: Vec3<f64>) -> f64 {
    let d = sub(a, b);
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_puts_the_eye_at_the_camera_origin() {
        let eye = [1.0, 2.0, 3.0];
        let t = Transform::look_at(eye, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap();
        let back = t.inverse().unwrap().point([0.0; 3]);
        assert!(distance(back, eye) < 1e-12, "{back:?}");
        assert!(t.point(eye).iter().all(|x| x.abs() < 1e-12));
    }

    #[test]
    fn rotation_keeps_lengths_and_composition_applies_right_first() {
        let r = Transform::rotate(90.0, [0.0, 0.0, 1.0]);
        let p = r.point([1.0, 0.0, 0.0]);
        assert!(distance(p, [0.0, 1.0, 0.0]) < 1e-12, "{p:?}");
        let t = Transform::translate([5.0, 0.0, 0.0]).then_local(&Transform::scale([2.0; 3]));
        assert_eq!(t.point([1.0, 0.0, 0.0]), [7.0, 0.0, 0.0]);
        assert_eq!(t.uniform_scale(), Some(2.0));
        assert_eq!(Transform::scale([1.0, 2.0, 1.0]).uniform_scale(), None);
    }
}
